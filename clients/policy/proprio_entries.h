#pragma once
/// @file Naming proprioception entries on the command line (`--proprio-ignore`).

#include <string>
#include <vector>

namespace uvd::policy {

/// The proprioception entries of `text` ("ee_vx,ee_vy,3": names of sim::proprio_fields() or
/// 0-based indices; empty: none), as indices in the order given. Throws std::invalid_argument
/// naming --proprio-ignore for an unknown name, an empty or repeated entry.
std::vector<int> proprio_entries(const std::string& text);

}  // namespace uvd::policy
