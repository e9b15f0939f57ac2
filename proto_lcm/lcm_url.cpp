/// @file default_lcm_url().

#include "proto_lcm/lcm_url.h"

#include <cstdlib>

namespace uvd::proto {

std::string default_lcm_url() {
  const char* from_env = std::getenv("LCM_DEFAULT_URL");
  return from_env != nullptr && *from_env != '\0' ? from_env : kBuiltinLcmUrl;
}

}  // namespace uvd::proto
