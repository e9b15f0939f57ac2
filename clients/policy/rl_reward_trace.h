#pragma once
/// @file A reward source that writes every observation's reward to a CSV file as it passes
/// them on: the record two runs (in process, over the bus) are compared by, frame by frame.

#include <memory>
#include <string>

#include "clients/policy/rl_rewards.h"

namespace uvd::policy {

/// Wraps `inner` (which must outlive it): every observe() appends one line per observation,
/// "env,episode,frame,goal,next_goal,reward" (the reward with 17 significant digits), to
/// `path`, which it creates with that header. Throws std::runtime_error naming the file when
/// it cannot be written.
std::unique_ptr<EnvRewards> make_traced_rewards(EnvRewards& inner, const std::string& path);

}  // namespace uvd::policy
