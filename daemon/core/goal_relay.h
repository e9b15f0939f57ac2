#pragma once
/// @file Goal relaying at run time (paper section 3.3, Appendix A.2).

#include <vector>

#include "daemon/core/embeddings.h"

namespace uvd {

/// How the relay decides to move to the next subgoal.
enum class RelayMode {
  kDistance,  ///< Switch when the normalised distance falls below epsilon.
  kBudgeted,  ///< Also respect each subgoal's budget within +-delta steps.
};

/// Parameters of the relay.
struct RelayParams {
  RelayMode mode = RelayMode::kBudgeted;
  double epsilon = 0.2;  ///< Normalised distance under which a subgoal counts as reached.
  int delta = 3;         ///< Budget tolerance in steps.
};

/// What the relay decided on one observation.
struct RelayStep {
  int goal_index = 0;                ///< Subgoal evaluated on this observation.
  int next_goal_index = 0;           ///< Subgoal to condition on from now (== count when done).
  int num_goals = 0;                 ///< Number of subgoals.
  int steps_on_goal = 0;             ///< Observations spent on goal_index, this one included.
  double distance = 0.0;             ///< ||e - g_i||.
  double normalized_distance = 0.0;  ///< distance / distance on the first observation on g_i.
  bool switched = false;             ///< Moved to the next subgoal after this observation.
  bool forced = false;               ///< The switch was forced by the budget.
  bool done = false;                 ///< The last subgoal has been passed.
};

/// Follows a list of subgoals on a stream of observation embeddings.
class GoalRelay {
 public:
  /// `subgoals` is K x D; `budgets` has K entries (only used in budgeted mode).
  GoalRelay(Embeddings subgoals, std::vector<int> budgets, RelayParams params);

  /// Evaluates one observation. After done, keeps reporting the last subgoal with done set.
  RelayStep observe(const Eigen::Ref<const Embedding>& observation);
  /// Starts over at the first subgoal.
  void reset();

  /// Index of the subgoal currently followed (== num_goals() when done).
  int current() const { return current_; }
  /// Number of subgoals.
  int num_goals() const { return static_cast<int>(subgoals_.rows()); }
  /// True once the last subgoal was passed.
  bool done() const { return current_ >= num_goals(); }
  /// The subgoal embeddings.
  const Embeddings& subgoals() const { return subgoals_; }

 private:
  Embeddings subgoals_;
  std::vector<int> budgets_;
  RelayParams params_;
  int current_ = 0;
  int steps_on_goal_ = 0;
  double reference_distance_ = 0.0;
};

}  // namespace uvd
