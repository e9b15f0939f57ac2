/// @file Timecodes.

#include "clients/cli/timecode.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

namespace uvd::cli {
namespace {

// A non-negative decimal number, the whole text ("12", "12.5"; no sign, no exponent).
bool parse_decimal(const std::string& text, double& value) {
  if (text.empty() || text.front() == '.' || text.back() == '.') return false;
  int dots = 0;
  for (const char c : text) {
    if (c == '.') {
      ++dots;
    } else if (c < '0' || c > '9') {
      return false;
    }
  }
  if (dots > 1) return false;
  value = std::stod(text);
  return std::isfinite(value);
}

}  // namespace

std::string timecode(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0)
    throw std::invalid_argument(fmt::format("time: {} s is not a time of a video", seconds));
  const auto ms = static_cast<std::int64_t>(std::llround(seconds * 1000.0));
  return fmt::format("{:02d}:{:02d}:{:02d}.{:03d}", ms / 3'600'000, ms / 60'000 % 60,
                     ms / 1000 % 60, ms % 1000);
}

double parse_time(const std::string& text) {
  const std::string expected =
      fmt::format("'{}' is not a time: give seconds (12.5 or 12.5s) or HH:MM:SS.mmm", text);
  std::string body = text;
  if (!body.empty() && body.back() == 's') body.pop_back();
  std::vector<std::string> parts(1);
  for (const char c : body) {
    if (c == ':')
      parts.emplace_back();
    else
      parts.back() += c;
  }
  if (parts.size() > 3 || (parts.size() > 1 && body.size() != text.size()))
    throw std::invalid_argument(expected);
  double total = 0;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    double value = 0;
    const bool last = i + 1 == parts.size();
    // Hours and minutes are whole numbers; minutes and seconds of a timecode are below 60.
    if (!parse_decimal(parts[i], value) || (!last && parts[i].find('.') != std::string::npos) ||
        (i > 0 && value >= 60))
      throw std::invalid_argument(expected);
    total = total * 60 + value;
  }
  return total;
}

}  // namespace uvd::cli
