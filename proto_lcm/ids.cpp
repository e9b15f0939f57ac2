/// @file Id validation.

#include "proto_lcm/ids.h"

#include <fmt/format.h>

namespace uvd::proto {

std::optional<std::string> task_id_problem(const std::string& id) {
  if (id.empty()) return "is empty";
  if (id.size() > kMaxTaskIdLength)
    return fmt::format("is {} characters long, the limit is {}", id.size(), kMaxTaskIdLength);
  if (id[0] == '.') return "starts with '.'";
  for (const char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok)
      return fmt::format("contains {:?}; only letters, digits, '.', '_' and '-' are allowed",
                         std::string(1, c));
  }
  return std::nullopt;
}

namespace {

// 1 to `limit` printable ASCII characters without spaces.
std::optional<std::string> printable_problem(const std::string& id, std::size_t limit) {
  if (id.empty()) return "is empty";
  if (id.size() > limit)
    return fmt::format("is {} characters long, the limit is {}", id.size(), limit);
  for (const char c : id) {
    if (c <= ' ' || c > '~')
      return fmt::format("contains character code {}; only printable ASCII without spaces",
                         static_cast<int>(static_cast<unsigned char>(c)));
  }
  return std::nullopt;
}

}  // namespace

std::optional<std::string> stream_id_problem(const std::string& id) {
  return printable_problem(id, kMaxStreamIdLength);
}

std::optional<std::string> encoder_fingerprint_problem(const std::string& fingerprint) {
  return printable_problem(fingerprint, kMaxEncoderFingerprintLength);
}

}  // namespace uvd::proto
