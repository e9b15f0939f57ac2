#pragma once
/// @file The kitchen MJCF (sim/assets/kitchen.xml), compiled into the binary.

#include <string>

namespace uvd::sim {

/// The MJCF text of the kitchen scene.
const std::string& kitchen_xml();

}  // namespace uvd::sim
