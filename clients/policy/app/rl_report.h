#pragma once
/// @file What `uvd-policy rl` writes at the end: curves.png (success and completion of the
/// training episodes against environment steps, and their return) and card.json (the run card).

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "clients/policy/rl_run.h"

namespace uvd::policy {

/// Draws curves.png of `curve` into `path`; `title` names the run. Throws std::runtime_error
/// naming the file if it cannot be written.
void write_rl_curves(const std::string& path, const std::vector<CurvePoint>& curve,
                     const std::string& title);

}  // namespace uvd::policy
