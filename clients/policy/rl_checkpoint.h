#pragma once
/// @file A reinforcement-learning run on disk: OUT/checkpoint/agent.pt (weights, normalisers,
/// optimiser) and progress.json (steps, curve, times, the greedy evaluation before training and
/// the settings a resumed run must share).

#include <nlohmann/json.hpp>
#include <string>

#include "clients/policy/ppo.h"
#include "clients/policy/rl_run.h"

namespace uvd::policy {

/// What a checkpoint holds beside the agent.
struct RlCheckpoint {
  RlProgress progress;      ///< Where the run is.
  RlEvaluation before;      ///< The untrained network's greedy evaluation.
  nlohmann::json settings;  ///< What a resumed run must share (reward, encoder, sizes, ...).
};

/// The checkpoint folder of run folder `out`.
std::string checkpoint_dir(const std::string& out);

/// Writes agent.pt and progress.json into checkpoint_dir(out), each replaced whole (written
/// beside, then renamed). Throws std::runtime_error naming the file.
void save_checkpoint(const std::string& out, const PpoAgent& agent, const RlCheckpoint& state);

/// Reads a checkpoint of `out` into `agent` and returns its state. Throws
/// std::invalid_argument "--resume: DIR: REASON" if it is missing or malformed, or if a setting
/// differs from `settings` (naming the setting and both values).
RlCheckpoint load_checkpoint(const std::string& out, PpoAgent& agent,
                             const nlohmann::json& settings);

/// JSON of an evaluation (the run card uses these too).
nlohmann::json evaluation_json(const RlEvaluation& evaluation);
/// JSON of the learning curve.
nlohmann::json curve_json(const std::vector<CurvePoint>& curve);
/// JSON of the environment and network times.
nlohmann::json times_json(const RlProgress& progress);

}  // namespace uvd::policy
