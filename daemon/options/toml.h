#pragma once
/// @file The TOML that option tables write (--print-config) and read back (--config): values
/// spelled so any TOML parser reads them, and a reader (toml++) of `key = value` lines whose
/// values are strings, numbers, booleans or arrays of them.

#include <cstdint>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace uvd::options {

/// A config file that cannot be used; the message names the file, the line and the reason.
struct ConfigFileError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

/// A TOML basic string: quoted, with `"`, `\` and control characters escaped.
std::string toml_string(const std::string& text);
/// A TOML integer.
std::string toml_integer(std::int64_t value);
/// A TOML integer for an unsigned value (throws std::out_of_range above INT64_MAX, which TOML
/// cannot hold).
std::string toml_unsigned(std::uint64_t value);
/// A TOML float that reads back to the same double ("0.08", "1.0", "1e-06", "inf", "nan").
std::string toml_float(double value);
/// `true` or `false`.
std::string toml_bool(bool value);

/// The TOML value of a number or bool (integers, floats and bools pick the spelling above).
template <typename T>
std::string toml_value(T value) {
  if constexpr (std::is_same_v<T, bool>) {
    return toml_bool(value);
  } else if constexpr (std::is_floating_point_v<T>) {
    return toml_float(value);
  } else if constexpr (std::is_unsigned_v<T>) {
    return toml_unsigned(value);
  } else {
    static_assert(std::is_integral_v<T>, "a TOML value is a number, a bool or a string");
    return toml_integer(value);
  }
}

/// One `key = value` line of a config file.
struct ConfigEntry {
  std::string key;                  ///< The key (an option's long name).
  std::vector<std::string> values;  ///< The value, unquoted and unescaped; one per array item.
  bool is_array = false;            ///< The value was an array (possibly empty).
  int line = 0;                     ///< 1-based line of the key, for messages.
};

/// Reads the entries of a config file in order. Throws ConfigFileError "SOURCE:LINE: reason"
/// for malformed TOML (toml++'s reason), repeated keys, tables, dotted keys, nested arrays and
/// values that are not strings, numbers or booleans (dates, inline tables).
std::vector<ConfigEntry> read_config_entries(std::istream& in, const std::string& source);

}  // namespace uvd::options
