#pragma once
/// @file Which LCM provider uvd programs use when none is given.

#include <cstddef>
#include <string>

namespace uvd::proto {

/// The built-in URL: host-local multicast (ttl=0) with a receive buffer large enough for
/// image-sized messages.
inline constexpr const char* kBuiltinLcmUrl =
    "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";

/// The largest message uvd programs send, and the largest frame uvdd accepts by default: the
/// receive buffer of kBuiltinLcmUrl. A message larger than a receiver's buffer arrives in more
/// fragments than the kernel keeps for it while the receiver is busy, and vanishes without a
/// trace; LCM itself reports nothing to either side.
inline constexpr std::size_t kMaxMessageBytes = 4194304;

/// The URL to use when none is given: $LCM_DEFAULT_URL if set and not empty (as LCM's own
/// tools do), else kBuiltinLcmUrl.
std::string default_lcm_url();

}  // namespace uvd::proto
