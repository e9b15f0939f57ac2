/// @file Tests of the linear-time decomposition: exact equality with the O(L^2) reference on
/// seeded random cases, and every edge case's defined behaviour.

#include "daemon/core/decompose.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "daemon/core/synthetic.h"
#include "tests/core/reference_decompose.h"

namespace uvd {
namespace {

using testing::reference_decompose;

// One random case: embeddings of a random structure and random parameters.
struct RandomCase {
  Embeddings embeddings;
  DecomposeParams params;
  std::string description;
};

RandomCase make_case(std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  auto uniform_int = [&](int lo, int hi) {
    return std::uniform_int_distribution<int>(lo, hi)(rng);
  };
  std::normal_distribution<double> normal(0.0, 1.0);
  RandomCase c;
  // Mostly short videos, some longer: the reference costs O(L^2) per iteration.
  const int size_class = uniform_int(0, 99);
  const int frames = size_class < 1    ? uniform_int(600, 1200)
                     : size_class < 10 ? uniform_int(200, 400)
                                       : uniform_int(1, 200);
  const int dim = uniform_int(0, 9) == 0 ? uniform_int(100, 300) : uniform_int(1, 16);
  const int structure = uniform_int(0, 6);
  c.embeddings.resize(frames, dim);
  switch (structure) {
    case 0:  // white noise
      for (int k = 0; k < c.embeddings.size(); ++k) c.embeddings.data()[k] = normal(rng);
      break;
    case 1: {  // random walk
      Eigen::RowVectorXf x = Eigen::RowVectorXf::Zero(dim);
      for (int i = 0; i < frames; ++i) {
        for (int k = 0; k < dim; ++k) x[k] += static_cast<float>(normal(rng));
        c.embeddings.row(i) = x;
      }
      break;
    }
    case 2: {  // piecewise demo with pauses, then trimmed to the frame count
      SyntheticDemoParams p;
      p.num_subtasks = uniform_int(1, 8);
      p.frames_per_subtask = std::max(2, frames / p.num_subtasks + 1);
      p.pause_frames = uniform_int(0, p.frames_per_subtask - 1);
      p.dim = dim;
      p.noise = std::uniform_real_distribution<double>(0.0, 0.2)(rng);
      p.seed = seed;
      c.embeddings = synthetic_demo(p).embeddings.topRows(frames);
      break;
    }
    case 3:  // constant
      c.embeddings.setConstant(static_cast<float>(normal(rng)));
      break;
    case 4: {  // runs of repeated frames: exact plateaus
      Eigen::RowVectorXf x(dim);
      for (int i = 0; i < frames; ++i) {
        if (i == 0 || uniform_int(0, 9) == 0) {
          for (int k = 0; k < dim; ++k) x[k] = static_cast<float>(normal(rng));
        }
        c.embeddings.row(i) = x;
      }
      break;
    }
    case 5:  // small integers: many exact ties in distances
      for (int k = 0; k < c.embeddings.size(); ++k) {
        c.embeddings.data()[k] = static_cast<float>(uniform_int(-2, 2));
      }
      break;
    case 6: {  // a huge common offset: small distances next to large norms
      const float offset = static_cast<float>(std::pow(10.0, uniform_int(2, 6)));
      for (int i = 0; i < frames; ++i) {
        for (int k = 0; k < dim; ++k) {
          c.embeddings(i, k) =
              offset + static_cast<float>(std::sin(0.05 * i * (k + 1)) + 0.1 * normal(rng));
        }
      }
      break;
    }
  }
  c.params.min_interval = uniform_int(0, 4) == 0 ? uniform_int(0, 5) : uniform_int(5, 40);
  const int gamma_class = uniform_int(0, 3);
  c.params.gamma = gamma_class == 0   ? 0.08
                   : gamma_class == 1 ? std::uniform_real_distribution<double>(0.005, 0.05)(rng)
                                      : std::uniform_real_distribution<double>(0.05, 3.0)(rng);
  if (uniform_int(0, 2) == 0) c.params.window = uniform_int(1, 250);
  c.params.normalize = uniform_int(0, 1) == 1;
  c.description = "seed " + std::to_string(seed) + ": L=" + std::to_string(frames) +
                  " D=" + std::to_string(dim) + " structure=" + std::to_string(structure) +
                  " m=" + std::to_string(c.params.min_interval) +
                  " gamma=" + std::to_string(c.params.gamma) +
                  " W=" + (c.params.window ? std::to_string(*c.params.window) : "unset") +
                  " normalize=" + std::to_string(c.params.normalize);
  return c;
}

// 10,000 seeded cases in 10 shards, so ctest can run them in parallel.
class RandomEquality : public ::testing::TestWithParam<int> {};

TEST_P(RandomEquality, LinearTimeEqualsReference) {
  constexpr int kCasesPerShard = 1000;
  int with_several_subgoals = 0;
  for (int k = 0; k < kCasesPerShard; ++k) {
    const std::uint64_t seed = static_cast<std::uint64_t>(GetParam()) * kCasesPerShard + k;
    const RandomCase c = make_case(seed);
    const std::vector<int> fast = decompose(c.embeddings, c.params);
    const std::vector<int> reference = reference_decompose(c.embeddings, c.params);
    ASSERT_EQ(fast, reference) << c.description;
    with_several_subgoals += fast.size() > 2;
  }
  // The cases must exercise real decompositions, not just trivial ones.
  EXPECT_GT(with_several_subgoals, kCasesPerShard / 4);
}

INSTANTIATE_TEST_SUITE_P(TenThousandCases, RandomEquality, ::testing::Range(0, 10));

TEST(Decompose, FloatAndDoubleInputsAgreeWithTheirReferences) {
  SyntheticDemoParams p;
  p.dim = 32;
  p.seed = 3;
  const Embeddings e = synthetic_demo(p).embeddings;
  const EmbeddingsD ed = e.cast<double>();
  DecomposeParams params;
  EXPECT_EQ(decompose(ed, params), reference_decompose(ed, params));
  EXPECT_EQ(decompose(e, params), decompose(ed, params));
}

TEST(Decompose, FindsTheSubtaskEndsOfASyntheticDemo) {
  SyntheticDemoParams p;
  p.num_subtasks = 5;
  p.frames_per_subtask = 80;
  p.pause_frames = 10;
  p.noise = 0.01;
  const SyntheticDemo demo = synthetic_demo(p);
  const std::vector<int> subgoals = decompose(demo.embeddings, DecomposeParams{});
  ASSERT_EQ(subgoals.size(), demo.completions.size());
  for (std::size_t k = 0; k < subgoals.size(); ++k) {
    // Each subgoal lies in the pause after its subtask's last moving frame.
    EXPECT_GE(subgoals[k], demo.completions[k] - 2) << k;
    EXPECT_LE(subgoals[k], demo.completions[k] + p.pause_frames + 1) << k;
  }
}

TEST(Decompose, EmptyInputIsAnError) {
  const Embeddings empty(0, 4);
  try {
    decompose(empty, DecomposeParams{});
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("L = 0"), std::string::npos) << e.what();
  }
}

TEST(Decompose, OneFrameIsItsOwnSubgoal) {
  const Embeddings one = Embeddings::Random(1, 8);
  EXPECT_EQ(decompose(one, DecomposeParams{}), std::vector<int>{0});
}

TEST(Decompose, ShortVideosKeepOnlyTheLastFrame) {
  DecomposeParams params;  // m = 18
  for (int frames : {2, 10, 18, 19}) {
    const Embeddings e = Embeddings::Random(frames, 4);
    EXPECT_EQ(decompose(e, params), std::vector<int>{frames - 1}) << frames;
  }
}

TEST(Decompose, ConstantEmbeddingsHaveNoMaxima) {
  const Embeddings e = Embeddings::Constant(500, 16, 0.25f);
  EXPECT_EQ(decompose(e, DecomposeParams{}), std::vector<int>{499});
  DecomposeParams normalized;
  normalized.normalize = true;  // d_lo = 0: the curve is left unscaled
  EXPECT_EQ(decompose(e, normalized), std::vector<int>{499});
}

TEST(Decompose, OneDimensionalEmbeddingsWork) {
  // Up and down in one dimension: a sawtooth whose teeth end every 50 frames.
  Embeddings e(200, 1);
  for (int i = 0; i < 200; ++i) e(i, 0) = static_cast<float>(i % 50);
  const std::vector<int> subgoals = decompose(e, DecomposeParams{});
  EXPECT_EQ(subgoals, reference_decompose(e, DecomposeParams{}));
  EXPECT_GE(subgoals.size(), 3u);
  EXPECT_EQ(subgoals.back(), 199);
}

TEST(Decompose, PlateausInTheSmoothedCurveAreNotMaxima) {
  // Frames 0..99 identical (a flat distance curve), then a move to the goal.
  Embeddings e(160, 2);
  for (int i = 0; i < 160; ++i) {
    const float t = i < 100 ? 0.0f : static_cast<float>(i - 99) / 60.0f;
    e(i, 0) = 1.0f - t;
    e(i, 1) = 0.0f;
  }
  const std::vector<int> subgoals = decompose(e, DecomposeParams{});
  EXPECT_EQ(subgoals, std::vector<int>{159});
  EXPECT_EQ(subgoals, reference_decompose(e, DecomposeParams{}));
}

TEST(Decompose, NonFiniteValuesNameTheFrame) {
  for (float bad :
       {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Embeddings e = Embeddings::Random(50, 3);
    e(37, 2) = bad;
    try {
      decompose(e, DecomposeParams{});
      FAIL() << "expected an error";
    } catch (const std::invalid_argument& error) {
      EXPECT_NE(std::string(error.what()).find("frame 37"), std::string::npos) << error.what();
    }
  }
}

TEST(Decompose, NormalizeWithZeroFirstDistanceLeavesTheCurveUnscaled) {
  // The first frame equals the last, so d_lo = 0 on the first iteration.
  SyntheticDemoParams p;
  p.seed = 5;
  Embeddings e = synthetic_demo(p).embeddings;
  e.row(0) = e.row(e.rows() - 1);
  DecomposeParams normalized;
  normalized.normalize = true;
  DecomposeParams plain;
  EXPECT_EQ(decompose(e, normalized), decompose(e, plain));
  EXPECT_EQ(decompose(e, normalized), reference_decompose(e, normalized));
}

TEST(Decompose, InvalidParametersNameTheField) {
  const Embeddings e = Embeddings::Random(30, 2);
  DecomposeParams p;
  p.gamma = 0.0;
  EXPECT_THROW(
      {
        try {
          decompose(e, p);
        } catch (const std::invalid_argument& error) {
          EXPECT_NE(std::string(error.what()).find("gamma"), std::string::npos);
          throw;
        }
      },
      std::invalid_argument);
  p = DecomposeParams{};
  p.min_interval = -1;
  EXPECT_THROW(decompose(e, p), std::invalid_argument);
  p = DecomposeParams{};
  p.window = 0;
  EXPECT_THROW(decompose(e, p), std::invalid_argument);
}

// The published ranges are exactly what validate() accepts: both ends in, one step out.
TEST(Decompose, ValidateAcceptsExactlyThePublishedRanges) {
  const auto accepted = [](auto set) {
    DecomposeParams p;
    set(p);
    try {
      validate(p);
      return true;
    } catch (const std::invalid_argument&) {
      return false;
    }
  };
  const auto m = DecomposeParams::kMinIntervalRange;
  EXPECT_TRUE(accepted([&](DecomposeParams& p) { p.min_interval = m.lo; }));
  EXPECT_TRUE(accepted([&](DecomposeParams& p) { p.min_interval = m.hi; }));
  EXPECT_FALSE(accepted([&](DecomposeParams& p) { p.min_interval = m.lo - 1; }));
  EXPECT_FALSE(accepted([&](DecomposeParams& p) { p.min_interval = m.hi + 1; }));
  const auto g = DecomposeParams::kGammaRange;
  EXPECT_TRUE(accepted([&](DecomposeParams& p) { p.gamma = g.lo; }));
  EXPECT_TRUE(accepted([&](DecomposeParams& p) { p.gamma = g.hi; }));
  EXPECT_FALSE(accepted([&](DecomposeParams& p) { p.gamma = g.lo * 0.999; }));
  EXPECT_FALSE(accepted([&](DecomposeParams& p) { p.gamma = g.hi * 1.001; }));
  EXPECT_FALSE(accepted([&](DecomposeParams& p) { p.gamma = std::nan(""); }));
  const auto w = DecomposeParams::kWindowRange;
  EXPECT_TRUE(accepted([&](DecomposeParams& p) { p.window = w.lo; }));
  EXPECT_TRUE(accepted([&](DecomposeParams& p) { p.window = w.hi; }));
  EXPECT_FALSE(accepted([&](DecomposeParams& p) { p.window = w.hi + 1; }));
  EXPECT_TRUE(accepted([](DecomposeParams&) {}));  // the defaults are valid
}

TEST(DecompositionCurves, EqualTheFullKernelBitForBitEvenWhenFarFramesDominate) {
  // Tiny distances near the goal, huge ones more than a kernel radius away: the far terms are
  // below 1e-17 of the centre weight but still change the curve, so they must be included.
  EmbeddingsD e(200, 1);
  for (int i = 0; i < 200; ++i) e(i, 0) = i < 100 ? 1e8 : 1e-6 * std::sin(0.3 * i);
  e(199, 0) = 0.0;
  for (bool normalize : {false, true}) {
    DecomposeParams params;
    params.normalize = normalize;
    const Embeddings ef = e.cast<float>();
    const auto curves = decomposition_curves(ef, params, {199});
    ASSERT_EQ(curves.size(), 1u);
    const std::vector<double> reference = testing::reference_curve(ef, 0, 199, params);
    ASSERT_EQ(curves[0].smoothed.size(), reference.size());
    for (std::size_t j = 0; j < reference.size(); ++j) {
      ASSERT_EQ(curves[0].smoothed[j], reference[j]) << "frame " << j;
    }
    EXPECT_EQ(decompose(ef, params), reference_decompose(ef, params));
  }
}

TEST(KernelRadius, IsTheLastOffsetAboveTheNegligibleWeight) {
  for (double gamma : {0.01, 0.08, 0.5, 2.0, 50.0}) {
    const int r = kernel_radius(gamma);
    EXPECT_GE(std::exp(-gamma * r * r), 1e-17) << gamma;
    EXPECT_LT(std::exp(-gamma * (r + 1) * (r + 1)), 1e-17) << gamma;
  }
  EXPECT_EQ(kernel_radius(0.08), 22);
}

TEST(Budgets, AreDifferencesFromMinusOne) {
  EXPECT_EQ(budgets({4, 10, 19}), (std::vector<int>{5, 6, 9}));
  EXPECT_EQ(budgets({0}), std::vector<int>{1});
}

TEST(Relabel, GivesEachFrameTheFirstSubgoalAtOrAfterIt) {
  EXPECT_EQ(relabel({2, 5}, 6), (std::vector<int>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(relabel({0}, 1), std::vector<int>{0});
}

TEST(DecompositionCurves, MatchTheIterationsAndMarkTheChosenMaxima) {
  SyntheticDemoParams p;
  p.seed = 11;
  const Embeddings e = synthetic_demo(p).embeddings;
  const DecomposeParams params;
  const std::vector<int> subgoals = decompose(e, params);
  const auto curves = decomposition_curves(e, params, subgoals);
  ASSERT_GE(curves.size(), subgoals.size() - 1);
  for (std::size_t k = 0; k + 1 < subgoals.size(); ++k) {
    const DecompositionCurve& curve = curves[k];
    EXPECT_EQ(curve.goal, subgoals[subgoals.size() - 1 - k]);
    ASSERT_TRUE(curve.chosen.has_value());
    const int chosen = *curve.chosen - curve.lo;
    EXPECT_GT(curve.smoothed[chosen], curve.smoothed[chosen - 1]);
    EXPECT_GT(curve.smoothed[chosen], curve.smoothed[chosen + 1]);
  }
}

}  // namespace
}  // namespace uvd
