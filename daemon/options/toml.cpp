/// @file Writing TOML values and reading the subset of TOML the option tables write.

#include "daemon/options/toml.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <istream>
#include <iterator>
#include <limits>
#include <map>
#include <regex>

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

// A TOML integer or float in decimal (underscores between digits allowed), or inf/nan.
const std::regex kNumber(
    R"([+-]?(inf|nan|(0|[1-9](_?[0-9])*)(\.[0-9](_?[0-9])*)?([eE][+-]?[0-9](_?[0-9])*)?))");

bool is_bare_key_char(char c) {
  return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// Appends code point `cp` as UTF-8.
void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out += static_cast<char>(cp);
  } else if (cp < 0x800) {
    out += static_cast<char>(0xC0 | (cp >> 6));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else if (cp < 0x10000) {
    out += static_cast<char>(0xE0 | (cp >> 12));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  } else {
    out += static_cast<char>(0xF0 | (cp >> 18));
    out += static_cast<char>(0x80 | ((cp >> 12) & 0x3F));
    out += static_cast<char>(0x80 | ((cp >> 6) & 0x3F));
    out += static_cast<char>(0x80 | (cp & 0x3F));
  }
}

// A recursive-descent reader over the whole text, tracking the line for messages.
class Reader {
 public:
  Reader(std::string text, std::string source) : text_(std::move(text)), source_(source) {}

  std::vector<ConfigEntry> entries() {
    std::vector<ConfigEntry> out;
    std::map<std::string, int> seen;  // key -> line
    for (skip_blank_lines(); !at_end(); skip_blank_lines()) {
      ConfigEntry entry;
      entry.line = line_;
      entry.key = key();
      skip_spaces();
      expect('=', "'=' after the key");
      skip_spaces();
      value(entry);
      skip_spaces();
      skip_comment();
      if (peek() == '\r' && peek(1) == '\n') next();
      if (!at_end() && peek() != '\n') fail("unexpected text after the value");
      const auto [it, inserted] = seen.emplace(entry.key, entry.line);
      if (!inserted)
        fail(fmt::format("'{}' is set twice (first on line {})", entry.key, it->second));
      out.push_back(std::move(entry));
    }
    return out;
  }

 private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw ConfigFileError(fmt::format("{}:{}: {}", source_, line_, reason));
  }

  bool at_end() const { return pos_ >= text_.size(); }
  char peek(std::size_t ahead = 0) const {
    return pos_ + ahead < text_.size() ? text_[pos_ + ahead] : '\0';
  }
  char next() {
    const char c = text_[pos_++];
    if (c == '\n') ++line_;
    return c;
  }
  void expect(char c, const char* what) {
    if (at_end() || peek() != c) fail(fmt::format("expected {}", what));
    next();
  }

  void skip_spaces() {
    while (!at_end() && (peek() == ' ' || peek() == '\t')) next();
  }
  void skip_comment() {
    if (peek() != '#') return;
    while (!at_end() && peek() != '\n') next();
  }
  // Spaces, comments, line breaks (CRLF too).
  void skip_blank_lines() {
    for (;;) {
      skip_spaces();
      skip_comment();
      if (peek() == '\r' && peek(1) == '\n') next();
      if (at_end() || peek() != '\n') return;
      next();
    }
  }

  std::string key() {
    if (peek() == '[') fail("tables ([section]) are not supported: keys are the long flag names");
    std::string out;
    while (!at_end() && is_bare_key_char(peek())) out += next();
    if (out.empty()) fail("expected a key (letters, digits, '-' and '_')");
    if (peek() == '.') fail("dotted keys are not supported: keys are the long flag names");
    return out;
  }

  void value(ConfigEntry& entry) {
    if (peek() == '[') {
      entry.is_array = true;
      next();
      for (;;) {
        skip_blank_lines();
        if (peek() == ']') break;
        if (peek() == '[') fail("nested arrays are not supported");
        entry.values.push_back(scalar());
        skip_blank_lines();
        if (peek() == ',') {
          next();
        } else if (peek() != ']') {
          fail("expected ',' or ']' in the array");
        }
      }
      next();
      return;
    }
    entry.values.push_back(scalar());
  }

  std::string scalar() {
    if (peek() == '"') return basic_string();
    if (peek() == '\'') return literal_string();
    if (peek() == '{') fail("inline tables are not supported");
    std::string token;
    while (!at_end() && std::string(" \t\r\n,]#").find(peek()) == std::string::npos)
      token += next();
    if (token == "true" || token == "false") return token;
    if (!std::regex_match(token, kNumber)) {
      fail(token.empty() ? std::string("expected a value")
                         : fmt::format("'{}' is not a string, number or boolean", token));
    }
    token.erase(std::remove(token.begin(), token.end(), '_'), token.end());
    return token;
  }

  std::string basic_string() {
    if (peek(1) == '"' && peek(2) == '"') fail("multi-line strings are not supported");
    next();
    std::string out;
    for (;;) {
      if (at_end() || peek() == '\n') fail("unterminated string");
      const char c = next();
      if (c == '"') return out;
      if (c == '\\') {
        out += escape();
      } else if ((c >= 0 && c < 0x20 && c != '\t') || c == 0x7f) {
        fail("control characters in a string must be escaped");
      } else {
        out += c;
      }
    }
  }

  std::string escape() {
    if (at_end()) fail("unterminated string");
    const char c = next();
    switch (c) {
      case 'b':
        return "\b";
      case 't':
        return "\t";
      case 'n':
        return "\n";
      case 'f':
        return "\f";
      case 'r':
        return "\r";
      case '"':
        return "\"";
      case '\\':
        return "\\";
      case 'u':
        return unicode(4);
      case 'U':
        return unicode(8);
      default:
        fail(fmt::format("invalid escape '\\{}' in a string", c));
    }
  }

  std::string unicode(int digits) {
    std::uint32_t cp = 0;
    for (int i = 0; i < digits; ++i) {
      const char c = at_end() ? '\0' : next();
      const auto hex = std::string("0123456789abcdef").find(static_cast<char>(std::tolower(c)));
      if (c == '\0' || hex == std::string::npos) fail("\\u and \\U take hexadecimal digits");
      cp = cp * 16 + static_cast<std::uint32_t>(hex);
    }
    if (cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF))
      fail(fmt::format("U+{:X} is not a Unicode scalar value", cp));
    std::string out;
    append_utf8(out, cp);
    return out;
  }

  std::string literal_string() {
    if (peek(1) == '\'' && peek(2) == '\'') fail("multi-line strings are not supported");
    next();
    std::string out;
    for (;;) {
      if (at_end() || peek() == '\n') fail("unterminated string");
      const char c = next();
      if (c == '\'') return out;
      out += c;
    }
  }

  std::string text_;
  std::string source_;
  std::size_t pos_ = 0;
  int line_ = 1;
};

}  // namespace

std::vector<ConfigEntry> read_config_entries(std::istream& in, const std::string& source) {
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return Reader(std::move(text), source).entries();
}

}  // namespace uvd::options
