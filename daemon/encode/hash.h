#pragma once
/// @file SHA-256 digests (OpenSSL) for encoder fingerprints.

#include <cstddef>
#include <initializer_list>
#include <string>
#include <string_view>

namespace uvd::encode {

/// Lower-case hex SHA-256 of a byte string.
std::string sha256_hex(std::string_view bytes);

/// Lower-case hex SHA-256 of a file's contents. Throws std::invalid_argument if unreadable.
std::string sha256_file_hex(const std::string& path);

/// The 16-hex-digit fingerprint of an encoder: SHA-256 over its parts, joined by newlines.
std::string fingerprint_of(std::initializer_list<std::string_view> parts);

}  // namespace uvd::encode
