/// @file Parsing of the subgoal selection method names.

#include "daemon/core/subgoal_method.h"

#include <cstdint>
#include <stdexcept>

namespace uvd {
namespace {

// A whole non-negative number, or std::invalid_argument naming `what`.
std::uint64_t parse_number(const std::string& text, const std::string& what) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos ||
      text.size() > 18) {
    throw std::invalid_argument(what + " must be a whole number, got '" + text + "'");
  }
  return std::stoull(text);
}

int parse_count(const std::string& text, const std::string& what) {
  const std::uint64_t value = parse_number(text, what);
  if (value < 1 || value > 100000000) {
    throw std::invalid_argument(what + " must be between 1 and 100000000, got " + text);
  }
  return static_cast<int>(value);
}

}  // namespace

SubgoalMethod parse_subgoal_method(const std::string& text) {
  SubgoalMethod method;
  method.text = text;
  const auto colon = text.find(':');
  const std::string name = text.substr(0, colon);
  const std::string rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  if (name == "uvd" || name == "final") {
    if (colon != std::string::npos) throw std::invalid_argument("'" + name + "' takes no argument");
    method.kind = name == "uvd" ? SubgoalMethod::Kind::kUvd : SubgoalMethod::Kind::kFinal;
  } else if (name == "equal") {
    method.kind = SubgoalMethod::Kind::kEqual;
    method.count = parse_count(rest, "N");
  } else if (name == "uniform" || name == "near") {
    // uniform:W (a subgoal every W frames), parsed as uvd-policy's --labels does; near:W is its
    // old name.
    method.kind = SubgoalMethod::Kind::kUniform;
    method.count = *parse_uniform_window(text);
  } else if (name == "random") {
    method.kind = SubgoalMethod::Kind::kRandom;
    const auto second = rest.find(':');
    method.count = parse_count(rest.substr(0, second), "N");
    if (second != std::string::npos) method.seed = parse_number(rest.substr(second + 1), "SEED");
  } else {
    throw std::invalid_argument(
        "unknown method '" + text +
        "'; expected uvd, final, equal:N, uniform:W (alias near:W) or random:N[:SEED]");
  }
  return method;
}

}  // namespace uvd
