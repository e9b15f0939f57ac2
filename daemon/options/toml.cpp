/// @file Writing TOML values; reading config files with toml++ (Debian libtomlplusplus-dev).

#include "daemon/options/toml.h"

#include <fmt/format.h>
#include <toml++/toml.h>

#include <algorithm>
#include <istream>
#include <iterator>
#include <limits>

namespace uvd::options {

std::string toml_string(const std::string& text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\b':
        out += "\\b";
        break;
      case '\t':
        out += "\\t";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\f':
        out += "\\f";
        break;
      case '\r':
        out += "\\r";
        break;
      default:
        if ((c >= 0 && c < 0x20) || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(c));
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string toml_integer(std::int64_t value) { return fmt::format("{}", value); }

std::string toml_unsigned(std::uint64_t value) {
  if (value > static_cast<std::uint64_t>(std::numeric_limits<std::int64_t>::max()))
    throw std::out_of_range(fmt::format("{} does not fit a TOML integer", value));
  return fmt::format("{}", value);
}

std::string toml_float(double value) {
  std::string text = fmt::format("{}", value);  // shortest text that reads back exactly
  if (text.find_first_not_of("-0123456789") == std::string::npos) text += ".0";
  return text;
}

std::string toml_bool(bool value) { return value ? "true" : "false"; }

namespace {

[[noreturn]] void refuse(const std::string& source, std::uint32_t line, const std::string& why) {
  throw ConfigFileError(fmt::format("{}:{}: {}", source, line, why));
}

// The text of a scalar as the option's own check parses it (strings unescaped by toml++).
std::string scalar_text(const toml::node& node, const std::string& key, const std::string& source) {
  if (const auto* text = node.as_string()) return text->get();
  if (const auto* integer = node.as_integer()) return toml_integer(integer->get());
  if (const auto* real = node.as_floating_point()) return toml_float(real->get());
  if (const auto* boolean = node.as_boolean()) return toml_bool(boolean->get());
  refuse(source, node.source().begin.line,
         node.is_array() ? fmt::format("'{}': nested arrays are not option values", key)
                         : fmt::format("'{}': not a string, number or boolean", key));
}

}  // namespace

std::vector<ConfigEntry> read_config_entries(std::istream& in, const std::string& source) {
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  toml::table table;
  try {
    table = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    refuse(source, e.source().begin.line, std::string(e.description()));
  }
  std::vector<ConfigEntry> entries;
  for (const auto& [key, node] : table) {
    ConfigEntry entry;
    entry.key = std::string(key.str());
    entry.line = static_cast<int>(key.source().begin.line);
    if (node.is_table())
      refuse(source, entry.line,
             fmt::format("'{}': tables and dotted keys are not options", entry.key));
    if (const auto* array = node.as_array()) {
      entry.is_array = true;
      for (const toml::node& item : *array)
        entry.values.push_back(scalar_text(item, entry.key, source));
    } else {
      entry.values.push_back(scalar_text(node, entry.key, source));
    }
    entries.push_back(std::move(entry));
  }
  // toml++ keeps keys sorted; keep the file's order.
  std::sort(entries.begin(), entries.end(),
            [](const ConfigEntry& a, const ConfigEntry& b) { return a.line < b.line; });
  return entries;
}

}  // namespace uvd::options
