#pragma once
/// @file This host's name, for telling the daemons of a fleet (and their files) apart.

#include <unistd.h>

#include <string>

namespace uvd::uvdd {

/// gethostname(), or "host" if it fails.
inline std::string host_name() {
  char name[256] = {};
  if (::gethostname(name, sizeof name - 1) != 0) return "host";
  return name;
}

}  // namespace uvd::uvdd
