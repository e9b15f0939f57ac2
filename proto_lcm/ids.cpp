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

namespace {

// The length of the UTF-8 sequence at text[at] and its code point, or 0 if it is not valid
// UTF-8 (truncated, overlong, a surrogate or beyond U+10FFFF).
std::size_t utf8_sequence(std::string_view text, std::size_t at, char32_t& code) {
  const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[at + k]); };
  const unsigned char lead = byte(0);
  std::size_t length = 0;
  if (lead < 0x80) {
    code = lead;
    return 1;
  } else if (lead >= 0xC2 && lead <= 0xDF) {
    length = 2;
    code = lead & 0x1F;
  } else if (lead >= 0xE0 && lead <= 0xEF) {
    length = 3;
    code = lead & 0x0F;
  } else if (lead >= 0xF0 && lead <= 0xF4) {
    length = 4;
    code = lead & 0x07;
  } else {
    return 0;
  }
  if (at + length > text.size()) return 0;
  for (std::size_t k = 1; k < length; ++k) {
    if ((byte(k) & 0xC0) != 0x80) return 0;
    code = (code << 6) | (byte(k) & 0x3F);
  }
  const char32_t smallest = length == 2 ? 0x80 : length == 3 ? 0x800 : 0x10000;
  if (code < smallest || code > 0x10FFFF || (code >= 0xD800 && code <= 0xDFFF)) return 0;
  return length;
}

bool is_control(char32_t code) { return code < 0x20 || (code >= 0x7F && code <= 0x9F); }

}  // namespace

std::optional<std::string> printable_text_problem(std::string_view text, std::size_t limit) {
  if (text.size() > limit)
    return fmt::format("is {} bytes long, the limit is {}", text.size(), limit);
  for (std::size_t at = 0; at < text.size();) {
    char32_t code = 0;
    const std::size_t length = utf8_sequence(text, at, code);
    if (length == 0)
      return fmt::format("byte {} (0x{:02x}) is not valid UTF-8", at,
                         static_cast<unsigned char>(text[at]));
    if (is_control(code))
      return fmt::format("byte {} is control character 0x{:02x}; only printable text", at,
                         static_cast<unsigned>(code));
    at += length;
  }
  return std::nullopt;
}

std::string escape_unprintable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t at = 0; at < text.size();) {
    char32_t code = 0;
    const std::size_t length = utf8_sequence(text, at, code);
    if (length == 0 || is_control(code)) {
      // A C1 control is two bytes in UTF-8: both are written escaped.
      const std::size_t bytes = length == 0 ? 1 : length;
      for (std::size_t k = 0; k < bytes; ++k)
        out += fmt::format("\\x{:02x}", static_cast<unsigned char>(text[at + k]));
      at += bytes;
    } else if (text[at] == '\\') {
      out += "\\\\";
      ++at;
    } else {
      out.append(text.substr(at, length));
      at += length;
    }
  }
  return out;
}

}  // namespace uvd::proto
