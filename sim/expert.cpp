#include "sim/expert.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace uvd::sim {
namespace {

constexpr double kOpen = -1.0;
constexpr double kClose = 1.0;
constexpr double kArrive = 0.012;  // waypoint reached (m)
constexpr double kReachTolerance = 0.008;
constexpr double kGain = 0.6;           // fraction of the remaining error commanded per step
constexpr double kAngularRate = 0.085;  // rad per step along a hinge
constexpr double kSlideRate = 0.02;     // m per step along a slide
constexpr double kKettleLift = 0.12;    // m above the counter while carrying
constexpr int kGraspWait = 8;
constexpr int kReleaseSteps = 2;
constexpr int kStallSteps = 10;

bool is_kettle(Subtask s) { return s == Subtask::kKettle; }

// An articulated part is close enough to where the expert wants it.
bool at_goal(const KitchenEnv& env, Subtask s) {
  const double tolerance = s == Subtask::kSlideCabinet ? 0.008 : 0.03;
  return std::abs(KitchenEnv::part_goal_value(s) - env.part_value(s)) < tolerance;
}

// Direction from which the gripper approaches (and leaves) each handle.
Eigen::Vector3d approach_offset(Subtask s) {
  return is_kettle(s) ? Eigen::Vector3d(0, 0, 0.08) : Eigen::Vector3d(0, -0.07, 0);
}

bool is_moving(ExpertPhase phase) {
  return phase == ExpertPhase::kApproach || phase == ExpertPhase::kReach ||
         phase == ExpertPhase::kManipulate || phase == ExpertPhase::kRetreat;
}

}  // namespace

ExpertTiming parse_expert_timing(const std::string& text, const std::string& option) {
  if (text == "human") return ExpertTiming::kHuman;
  if (text == "regular") return ExpertTiming::kRegular;
  throw std::invalid_argument(option + ": '" + text + "' is not one of human, regular");
}

const char* expert_timing_name(ExpertTiming timing) {
  return timing == ExpertTiming::kHuman ? "human" : "regular";
}

ExpertParams ExpertParams::with_timing(ExpertTiming timing) {
  ExpertParams p;
  if (timing == ExpertTiming::kHuman) {
    p.movement_speed_jitter = 0.5;  // each movement at 0.5x-1.5x (capped by the robot)
    p.pause_max = 20;               // after a subtask: 0-20 steps (0-1.3 s)
    p.pause_before_max = 20;        // before a subtask: 0-20 steps
    p.hesitation_rate = 0.04;       // about once every 25 moving steps ...
    p.hesitation_min = 3;           // ... a stop of 3-15 steps
    p.hesitation_max = 15;
  }
  return p;
}

const char* phase_name(ExpertPhase phase) {
  switch (phase) {
    case ExpertPhase::kApproach:
      return "approach";
    case ExpertPhase::kReach:
      return "reach";
    case ExpertPhase::kGrasp:
      return "grasp";
    case ExpertPhase::kManipulate:
      return "manipulate";
    case ExpertPhase::kRelease:
      return "release";
    case ExpertPhase::kRetreat:
      return "retreat";
    case ExpertPhase::kPause:
      return "pause";
    case ExpertPhase::kDone:
      return "done";
  }
  return "?";
}

ScriptedExpert::ScriptedExpert(std::vector<Subtask> order, std::uint64_t seed, ExpertParams params)
    : order_(std::move(order)), params_(params), rng_(seed) {
  if (order_.empty()) throw std::invalid_argument("expert: empty task order");
  if (params_.speed <= 0 || params_.speed > KitchenEnv::kMaxDisplacement) {
    throw std::invalid_argument("expert.speed: must be in (0, 0.045] m per step");
  }
  if (params_.pause_min < 0 || params_.pause_max < params_.pause_min) {
    throw std::invalid_argument("expert.pause_max: must be >= pause_min >= 0");
  }
  if (params_.movement_speed_jitter < 0 || params_.movement_speed_jitter >= 1) {
    throw std::invalid_argument("expert.movement_speed_jitter: must be in [0, 1)");
  }
  if (params_.pause_before_max < 0) {
    throw std::invalid_argument("expert.pause_before_max: must be >= 0");
  }
  if (params_.hesitation_rate < 0 || params_.hesitation_rate > 1) {
    throw std::invalid_argument("expert.hesitation_rate: must be in [0, 1]");
  }
  if (params_.hesitation_min < 0 || params_.hesitation_max < params_.hesitation_min) {
    throw std::invalid_argument("expert.hesitation_max: must be >= hesitation_min >= 0");
  }
  const double scale = 1.0 + std::uniform_real_distribution<double>(-params_.speed_jitter,
                                                                    params_.speed_jitter)(rng_);
  episode_speed_ = std::min(params_.speed * scale, KitchenEnv::kMaxDisplacement);
  speed_ = episode_speed_;
}

void ScriptedExpert::draw_movement_speed() {
  if (params_.movement_speed_jitter <= 0) return;  // regular timing draws nothing
  const double j = params_.movement_speed_jitter;
  movement_scale_ = 1.0 + std::uniform_real_distribution<double>(-j, j)(rng_);
  speed_ = std::min(episode_speed_ * movement_scale_, KitchenEnv::kMaxDisplacement);
}

bool ScriptedExpert::start_hesitation() {
  if (params_.hesitation_rate <= 0) return false;  // regular timing draws nothing
  if (std::uniform_real_distribution<double>(0, 1)(rng_) >= params_.hesitation_rate) return false;
  still_steps_ =
      std::uniform_int_distribution<int>(params_.hesitation_min, params_.hesitation_max)(rng_);
  return still_steps_ > 0;
}

Eigen::Vector3d ScriptedExpert::jitter() {
  std::uniform_real_distribution<double> u(-params_.waypoint_jitter, params_.waypoint_jitter);
  return Eigen::Vector3d(u(rng_), u(rng_), u(rng_));
}

void ScriptedExpert::enter(ExpertPhase phase) {
  phase_ = phase;
  phase_steps_ = 0;
  if (is_moving(phase)) draw_movement_speed();
}

void ScriptedExpert::start_subtask(const KitchenEnv& env) {
  const Subtask s = order_[current_];
  approach_ = env.handle_position(s) + approach_offset(s) + jitter();
  kettle_waypoint_ = 0;
  stalled_steps_ = 0;
  best_progress_ = 0.0;
  enter(ExpertPhase::kApproach);
}

void ScriptedExpert::next_subtask() {
  ++current_;
  subtask_steps_ = 0;
  retries_ = 0;
  giving_up_ = false;
  if (current_ >= static_cast<int>(order_.size())) enter(ExpertPhase::kDone);
  started_ = false;
}

void ScriptedExpert::give_up() {
  failed_.push_back(order_[current_]);
  giving_up_ = true;  // finish the release and retreat, then move on
  enter(ExpertPhase::kRelease);
}

Action ScriptedExpert::move_towards(const KitchenEnv& env, const Eigen::Vector3d& aim,
                                    double gripper) {
  Eigen::Vector3d d = kGain * (aim - env.ee_position());
  if (d.norm() > speed_) d *= speed_ / d.norm();
  std::normal_distribution<double> noise(0.0, params_.action_noise);
  for (int i = 0; i < 3; ++i) d[i] += noise(rng_);
  return Action{d, gripper};
}

Action ScriptedExpert::manipulate(const KitchenEnv& env) {
  const Subtask s = order_[current_];
  if (is_kettle(s)) {
    const Eigen::Vector3d handle = env.handle_position(s);
    const Eigen::Vector3d target = env.kettle_target();
    const double rest = target.z() + env.kettle_handle_height() + 0.004;
    const Eigen::Vector3d waypoints[3] = {
        Eigen::Vector3d(handle.x(), handle.y(), rest + kKettleLift),
        Eigen::Vector3d(target.x(), target.y(), rest + kKettleLift),
        Eigen::Vector3d(target.x(), target.y(), rest)};
    // The first waypoint is fixed when the lift starts.
    if (phase_steps_ == 0) approach_ = waypoints[0];
    const Eigen::Vector3d aim = kettle_waypoint_ == 0 ? approach_ : waypoints[kettle_waypoint_];
    if ((env.ee_position() - aim).norm() < kArrive) {
      if (kettle_waypoint_ == 2) {
        enter(ExpertPhase::kRelease);
        return Action::hold(kOpen);
      }
      ++kettle_waypoint_;
      draw_movement_speed();
    }
    return move_towards(env, aim, kClose);
  }
  const double value = env.part_value(s);
  const double goal = KitchenEnv::part_goal_value(s);
  const double remaining = goal - value;
  const bool slide = s == Subtask::kSlideCabinet;
  if (at_goal(env, s)) {
    enter(ExpertPhase::kRelease);
    return Action::hold(kOpen);
  }
  // Stall detection: the part stopped following (the grasp slipped).
  const double progress = std::abs(goal) - std::abs(remaining);
  if (progress > best_progress_ + 1e-3) {
    best_progress_ = progress;
    stalled_steps_ = 0;
  } else if (++stalled_steps_ > kStallSteps) {
    enter(ExpertPhase::kRelease);
    return Action::hold(kOpen);
  }
  const double rate = (slide ? kSlideRate : kAngularRate) * movement_scale_;
  const double step = std::copysign(std::min(rate, std::abs(remaining)), remaining);
  return move_towards(env, env.handle_position_at(s, value + step), kClose);
}

Action ScriptedExpert::retry(const KitchenEnv& env) {
  if (++retries_ >= params_.max_retries) {
    give_up();
  } else {
    start_subtask(env);
  }
  return Action::hold(kOpen);
}

Action ScriptedExpert::release(const KitchenEnv& env) {
  const Subtask s = order_[current_];
  if (phase_steps_ == 1) {
    retreat_ =
        env.ee_position() + approach_offset(s).normalized() * params_.retreat + 0.3 * jitter();
  }
  if (phase_steps_ <= kReleaseSteps) return Action::hold(kOpen);
  // A stalled part (not at its goal, not given up) is attempted again.
  const bool finished = giving_up_ || is_kettle(s) || at_goal(env, s);
  if (!finished) return retry(env);
  // The demonstration ends when the last subtask is done (no retreat).
  if (current_ + 1 == static_cast<int>(order_.size())) {
    next_subtask();
    return Action::hold(kOpen);
  }
  enter(params_.retreat > 0 ? ExpertPhase::kRetreat : ExpertPhase::kPause);
  pause_length_ = std::uniform_int_distribution<int>(params_.pause_min, params_.pause_max)(rng_);
  return decide(env);
}

Action ScriptedExpert::act(const KitchenEnv& env) {
  const Action action = decide(env);
  last_gripper_ = action.gripper;
  return action;
}

Action ScriptedExpert::decide(const KitchenEnv& env) {
  if (phase_ == ExpertPhase::kDone) return Action::hold(kOpen);
  if (!started_) {
    start_subtask(env);
    started_ = true;
    if (params_.pause_before_max > 0) {
      still_steps_ = std::uniform_int_distribution<int>(0, params_.pause_before_max)(rng_);
    }
  }
  // Standing still (a pause before the subtask or a hesitation) keeps the gripper as it is.
  if (still_steps_ > 0 || (is_moving(phase_) && start_hesitation())) {
    --still_steps_;
    return Action::hold(last_gripper_);
  }
  const Subtask s = order_[current_];
  ++phase_steps_;
  if (++subtask_steps_ > params_.max_steps_per_subtask && !giving_up_) give_up();

  switch (phase_) {
    case ExpertPhase::kApproach:
      if ((env.ee_position() - approach_).norm() < kArrive) {
        enter(ExpertPhase::kReach);
        return decide(env);
      }
      return move_towards(env, approach_, kOpen);
    case ExpertPhase::kReach: {
      const Eigen::Vector3d handle = env.handle_position(s);
      if ((env.ee_position() - handle).norm() < kReachTolerance || phase_steps_ > 12) {
        enter(ExpertPhase::kGrasp);
        return move_towards(env, handle, kClose);
      }
      return move_towards(env, handle, kOpen);
    }
    case ExpertPhase::kGrasp:
      if (env.grasped() == s) {
        enter(ExpertPhase::kManipulate);
        return manipulate(env);
      }
      if (phase_steps_ > kGraspWait) return retry(env);
      return move_towards(env, env.handle_position(s), kClose);
    case ExpertPhase::kManipulate:
      return manipulate(env);
    case ExpertPhase::kRelease:
      return release(env);
    case ExpertPhase::kRetreat:
      if ((env.ee_position() - retreat_).norm() < kArrive || phase_steps_ > 20) {
        enter(ExpertPhase::kPause);
        return decide(env);
      }
      return move_towards(env, retreat_, kOpen);
    case ExpertPhase::kPause:
      if (phase_steps_ > pause_length_) {
        next_subtask();
        return decide(env);
      }
      return Action::hold(kOpen);
    case ExpertPhase::kDone:
      break;
  }
  return Action::hold(kOpen);
}

}  // namespace uvd::sim
