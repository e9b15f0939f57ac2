#pragma once
/// @file The training samples of goal-conditioned behaviour cloning: every frame of the
/// demonstrations with its action, proprioception and goal label.

#include <cstdint>
#include <vector>

#include "clients/policy/demo_dataset.h"
#include "clients/policy/goal_labels.h"

namespace uvd::policy {

/// Every frame of the demonstrations with its action, proprioception and goal frame.
struct TrainingSet {
  Embeddings embeddings;  ///< N x D, the frames of all demonstrations stacked.
  FrameMatrix actions;    ///< N x A.
  FrameMatrix proprio;    ///< N x P.
  std::vector<int> goal;  ///< Per row, the row of its goal frame in `embeddings`.
  /// Rows trained on (batches are drawn from these); empty: every row. Rows left out still
  /// serve as goal frames.
  std::vector<int> samples;

  /// Number of frames N.
  int size() const { return static_cast<int>(embeddings.rows()); }
  /// Number of rows batches are drawn from.
  int sample_count() const { return samples.empty() ? size() : static_cast<int>(samples.size()); }
};

/// Leaves out of the training samples the idle steps of the demonstrations: an action whose
/// end-effector displacement (the first three entries) is shorter than `min_displacement`
/// metres and whose gripper entry (the fourth) has the same sign as the step before. The pauses
/// and hesitations of a demonstrator look like the moving states around them; trained on, they
/// teach the policy to stand still there. Returns how many rows were left out (0 for
/// min_displacement <= 0). Throws std::invalid_argument if actions have fewer than 4 entries.
int drop_idle_samples(TrainingSet& set, const std::vector<EmbeddedEpisode>& demos,
                      double min_displacement);

/// Moves each grasp of the demonstrations `lead` frames earlier in the labels: the `lead` frames
/// before one where the gripper command turns from open (<= 0) to closed (> 0) get that closed
/// command (within the same demonstration, never across an earlier closed frame). The
/// demonstrator closes only when the end-effector is within a few millimetres of the handle; a
/// policy that stops a centimetre or two short never sees "close" there, while the sim grasps
/// anywhere within KitchenEnv::kGraspRadius. Call before drop_idle_samples and
/// weight_grasp_frames (the grasp frame they find is the new, earlier one). Returns the number of
/// frames relabelled (0 for lead <= 0). Throws std::invalid_argument as drop_idle_samples.
int lead_grasp_labels(TrainingSet& set, const std::vector<EmbeddedEpisode>& demos, int lead);

/// Makes the frames at which the demonstrator closes its gripper (the command turns from open,
/// <= 0, to closed, > 0: grasping a handle) `weight` times as likely in a batch: each such sample
/// row gets weight - 1 more entries in set.samples (every row counts as a sample if set.samples
/// is empty). There is one such frame per grasp among the approach frames before it, which say
/// "open", so a policy trained with weight 1 hovers at the handle without closing. Returns the
/// number of such rows among the samples (none are added for weight <= 1). Throws
/// std::invalid_argument as drop_idle_samples.
int weight_grasp_frames(TrainingSet& set, const std::vector<EmbeddedEpisode>& demos, int weight);

/// Stacks `demos` with each frame's goal from goal_frames(). Throws std::invalid_argument for
/// no demos or demos of different sizes of embedding, action or proprioception.
TrainingSet make_training_set(const std::vector<EmbeddedEpisode>& demos, const LabelMethod& method,
                              const DecomposeParams& params, std::uint64_t seed);

}  // namespace uvd::policy
