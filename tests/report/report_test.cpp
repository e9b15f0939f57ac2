/// @file Figures: ticks, line plots, contact sheets and the decomposition report on a real
/// encoded scene (pixel encoder over frames rendered with OpenCV).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "daemon/encode/pixel_encoder.h"
#include "daemon/report/bar_chart.h"
#include "daemon/report/contact_sheet.h"
#include "daemon/report/decomposition_report.h"
#include "daemon/report/plot.h"
#include "tests/fixtures/test_media.h"

namespace uvd::report {
namespace {

namespace fs = std::filesystem;

// Pixels of `image` within `tolerance` of `colour` (BGR).
int count_colour(const cv::Mat& image, const cv::Scalar& colour, int tolerance = 10) {
  cv::Mat mask;
  cv::inRange(image, colour - cv::Scalar::all(tolerance), colour + cv::Scalar::all(tolerance),
              mask);
  return cv::countNonZero(mask);
}

DecompositionReport scene_report(bool with_frames) {
  encode::PixelEncoder encoder;
  std::vector<cv::Mat> frames;
  DecompositionReport r;
  for (int t = 0; t < 90; ++t) {
    frames.push_back(encode::testing::scene_frame(t, 30, 320, 240));
    r.times.push_back(t / 30.0);
  }
  r.embeddings = encoder.encode(frames);
  r.params.min_interval = 10;
  r.subgoals = decompose(r.embeddings, r.params);
  if (with_frames) r.thumbnails = frames;
  r.source = "scene";
  r.encoder = {{"name", "pixel"}, {"dim", encoder.dim()}, {"fingerprint", encoder.fingerprint()}};
  r.extra = {{"fps", 30.0}};
  return r;
}

TEST(NiceTicks, CoverTheRangeWithRoundSteps) {
  const auto ticks = nice_ticks(0, 437, 10);
  ASSERT_GE(ticks.size(), 5u);
  EXPECT_EQ(ticks.front(), 0);
  EXPECT_EQ(ticks[1] - ticks[0], 50);
  EXPECT_LE(ticks.back(), 437);
  const auto small = nice_ticks(0.013, 0.29, 6);
  EXPECT_NEAR(small[1] - small[0], 0.05, 1e-12);
  EXPECT_EQ(nice_ticks(3, 3, 5).size(), 1u);
}

TEST(LinePlot, DrawsSeriesMarkersAndLegend) {
  LinePlot plot;
  plot.title = "test";
  plot.x_label = "x";
  plot.y_label = "y";
  plot.size = {800, 500};
  LineSeries s;
  for (int i = 0; i < 50; ++i) {
    s.x.push_back(i);
    s.y.push_back(std::sin(i / 8.0));
  }
  s.colour = palette(1);
  s.label = "sine";
  plot.series.push_back(s);
  plot.markers.push_back({10, std::sin(10 / 8.0), palette(2), "max"});
  plot.vertical_lines.push_back({25, cv::Scalar::all(40), "g0", true});
  const cv::Mat img = render_line_plot(plot);
  ASSERT_EQ(img.size(), cv::Size(800, 500));
  EXPECT_GT(count_colour(img, palette(1)), 200);               // the line and its legend swatch
  EXPECT_GT(count_colour(img, palette(2)), 20);                // the marker
  EXPECT_GT(count_colour(img, cv::Scalar::all(30), 25), 500);  // axes, ticks, text
}

TEST(BarChart, BarHeightsFollowTheValues) {
  BarChart chart;
  chart.title = "t";
  chart.groups = {"a", "b"};
  chart.size = {800, 500};
  chart.series.push_back({"low", {0.1, 0.1}, {}, palette(1)});
  chart.series.push_back({"high", {0.8, 0.8}, {0.05, 0.05}, palette(2)});
  const cv::Mat img = render_bar_chart(chart);
  ASSERT_EQ(img.size(), cv::Size(800, 500));
  // Two bars each plus the legend swatch; the high bars cover ~8x the low bars' area.
  const int low = count_colour(img, palette(1));
  const int high = count_colour(img, palette(2));
  EXPECT_GT(low, 100);
  EXPECT_GT(high, 6 * low);
  EXPECT_LT(high, 10 * low);
}

TEST(BarChart, RefusesASeriesWithoutOneValuePerGroup) {
  BarChart chart;
  chart.groups = {"a", "b"};
  chart.series.push_back({"short", {0.5}, {}, palette(0)});
  EXPECT_THROW(render_bar_chart(chart), std::invalid_argument);
}

TEST(ContactSheet, LaysOutTilesWithCaptions) {
  ContactSheet sheet;
  sheet.title = "four frames";
  sheet.tile_width = 200;
  for (int i = 0; i < 4; ++i)
    sheet.tiles.push_back({encode::testing::scene_frame(i * 20, 20, 320, 240),
                           "g" + std::to_string(i), "frame " + std::to_string(i * 20), palette(i)});
  sheet.columns = 4;
  const cv::Mat img = render_contact_sheet(sheet);
  EXPECT_GE(img.cols, 4 * 200);  // one row of four
  EXPECT_GT(count_colour(img, palette(3)), 100);
  sheet.columns = 2;
  EXPECT_LT(render_contact_sheet(sheet).cols, img.cols);
  EXPECT_THROW(render_contact_sheet(ContactSheet{}), std::invalid_argument);
}

TEST(DecompositionReport, WritesTheThreeFiles) {
  const DecompositionReport r = scene_report(true);
  ASSERT_GE(r.subgoals.size(), 2u);
  const fs::path dir = fs::path(::testing::TempDir()) / "uvd_report_full";
  fs::remove_all(dir);
  const ReportFiles files = write_decomposition_report(dir.string(), r);
  const cv::Mat curves = cv::imread(files.curves_png);
  const cv::Mat sheet = cv::imread(files.subgoals_png);
  ASSERT_FALSE(curves.empty());
  ASSERT_FALSE(sheet.empty());
  EXPECT_EQ(curves.size(), cv::Size(1800, 900));
  // One colour per iteration in the curves; one accent per subgoal in the sheet.
  for (std::size_t k = 0; k < std::min<std::size_t>(r.subgoals.size(), 3); ++k) {
    EXPECT_GT(count_colour(curves, palette(static_cast<int>(k))), 200) << k;
    EXPECT_GT(count_colour(sheet, palette(static_cast<int>(k))), 100) << k;
  }
  std::ifstream in(files.report_json);
  const auto json = nlohmann::json::parse(in);
  ASSERT_EQ(json.at("subgoals").size(), r.subgoals.size());
  for (std::size_t k = 0; k < r.subgoals.size(); ++k) {
    EXPECT_EQ(json["subgoals"][k]["frame"].get<int>(), r.subgoals[k]);
    EXPECT_NEAR(json["subgoals"][k]["time_s"].get<double>(), r.subgoals[k] / 30.0, 1e-9);
  }
  EXPECT_EQ(json["num_frames"], 90);
  EXPECT_EQ(json["encoder"]["name"], "pixel");
  EXPECT_EQ(json["fps"], 30.0);
  EXPECT_EQ(json["curves"].size(), decomposition_curves(r.embeddings, r.params, r.subgoals).size());
  EXPECT_EQ(json["files"]["subgoals"], "subgoals.png");
}

TEST(DecompositionReport, WithoutFramesOnlyCurvesAndJson) {
  const DecompositionReport r = scene_report(false);
  const fs::path dir = fs::path(::testing::TempDir()) / "uvd_report_curves";
  fs::remove_all(dir);
  const ReportFiles files = write_decomposition_report(dir.string(), r);
  EXPECT_TRUE(fs::exists(files.curves_png));
  EXPECT_TRUE(files.subgoals_png.empty());
  EXPECT_FALSE(fs::exists(dir / "subgoals.png"));
  EXPECT_THROW(render_subgoal_sheet(r), std::invalid_argument);
}

TEST(DecompositionReport, UnwritableDirectoryNamesThePath) {
  const fs::path file = fs::path(::testing::TempDir()) / "uvd_report_blocker";
  std::ofstream(file) << "a file, not a directory";
  try {
    write_decomposition_report((file / "sub").string(), scene_report(false));
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("uvd_report_blocker"), std::string::npos);
  }
}

}  // namespace
}  // namespace uvd::report
