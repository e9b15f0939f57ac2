#pragma once
/// @file One typed option of a program's option table: its name, default, bounds and doc, and
/// what they drive (the CLI11 flag with its checks and --help text, the --print-config value).
/// Each program keeps its own Config struct and builds its table with number(), text(),
/// choice(), flag() and list(); option_table.h has what works on a whole table.

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "daemon/options/toml.h"

namespace uvd::options {

/// The longest value of a text option (and of one entry of a list option) unless the option
/// declares its own: a path's (PATH_MAX). A longer one is refused without being echoed.
inline constexpr std::size_t kMaxTextLength = 4096;

/// One option of a program's Config: declared once, used by every place that needs it.
template <typename Config>
struct Option {
  std::string name;           ///< Flag (--name) and config-file key.
  std::string doc;            ///< One-line description.
  std::string bounds;         ///< Human-readable bounds: "[1, 64]", "png|mp4", "path".
  std::string default_value;  ///< The declared default, as a TOML value.
  std::function<void(Config&)> set_default;                ///< Applies the default.
  std::function<void(CLI::App&, Config&)> add_to;          ///< Declares --name with its checks.
  std::function<std::string(const Config&)> format_value;  ///< The current value, as TOML.
};

/// A program's options, in --help and --print-config order.
template <typename Config>
using OptionTable = std::vector<Option<Config>>;

namespace detail {

// Keeps a parameter out of template argument deduction (the field alone decides T).
template <typename T>
struct NonDeduced {
  using type = T;
};
template <typename T>
using NonDeducedT = typename NonDeduced<T>::type;

// The parts every kind of option shares; `add_to` and the bounds are the kind's own.
template <typename Config, typename T, typename Format>
Option<Config> make_option(std::string name, T Config::*field, T def, std::string bounds,
                           std::string doc, Format format) {
  Option<Config> o;
  o.name = std::move(name);
  o.doc = std::move(doc);
  o.bounds = std::move(bounds);
  o.default_value = format(def);
  o.set_default = [field, def](Config& c) { c.*field = def; };
  o.format_value = [field, format](const Config& c) { return format(c.*field); };
  return o;
}

// CLI::Range compares, and every comparison with NaN is false: NaN is refused before it.
inline CLI::Validator refuse_nan() {
  return CLI::Validator(
      [](std::string& input) {
        double value = 0;
        if (CLI::detail::lexical_cast(input, value) && std::isnan(value))
          return "Value " + input + " is not a number";
        return std::string();
      },
      "");
}

// Refuses a value longer than `max_length` characters, naming its length, not the value.
inline CLI::Validator max_length_check(std::size_t max_length) {
  return CLI::Validator(
      [max_length](std::string& input) {
        if (input.size() <= max_length) return std::string();
        return fmt::format("{} characters, over the {} allowed", input.size(), max_length);
      },
      "");
}

}  // namespace detail

/// A number in [lo, hi]: int, std::int64_t, std::uint64_t or double (never NaN). Throws
/// std::logic_error if the default is outside the bounds (a mistake in the table, caught when it is
/// built).
template <typename Config, typename T>
Option<Config> number(std::string name, T Config::*field, detail::NonDeducedT<T> def,
                      detail::NonDeducedT<T> lo, detail::NonDeducedT<T> hi, std::string doc) {
  static_assert(std::is_arithmetic_v<T> && !std::is_same_v<T, bool>, "use flag() for a bool");
  if (!(lo <= def && def <= hi))
    throw std::logic_error(
        fmt::format("option --{}: default {} outside [{}, {}]", name, def, lo, hi));
  Option<Config> o =
      detail::make_option(std::move(name), field, def, fmt::format("[{}, {}]", lo, hi),
                          std::move(doc), [](T value) { return toml_value(value); });
  o.add_to = [name = o.name, doc = o.doc, field, lo, hi](CLI::App& app, Config& c) {
    CLI::Option* option = app.add_option("--" + name, c.*field, doc);
    if constexpr (std::is_floating_point_v<T>) option->check(detail::refuse_nan());
    option->check(CLI::Range(lo, hi))->capture_default_str();
  };
  return o;
}

/// Free text of at most `max_length` characters; `bounds` says what it is for --help and
/// --print-config ("path", "any text"). Throws std::logic_error if the default is longer.
template <typename Config>
Option<Config> text(std::string name, std::string Config::*field, std::string def,
                    std::string bounds, std::string doc, std::size_t max_length = kMaxTextLength) {
  if (def.size() > max_length)
    throw std::logic_error(
        fmt::format("option --{}: default longer than {} characters", name, max_length));
  Option<Config> o = detail::make_option(std::move(name), field, std::move(def), std::move(bounds),
                                         std::move(doc), &toml_string);
  // Numbers and choices show their bounds through CLI11's checks; text says what it is here.
  o.add_to = [name = o.name, help = fmt::format("{} ({})", o.doc, o.bounds), field, max_length](
                 CLI::App& app, Config& c) {
    app.add_option("--" + name, c.*field, help)
        ->check(detail::max_length_check(max_length))
        ->capture_default_str();
  };
  return o;
}

/// One of `choices`. Throws std::logic_error if the default is not one of them.
template <typename Config>
Option<Config> choice(std::string name, std::string Config::*field, std::string def,
                      std::vector<std::string> choices, std::string doc) {
  if (std::find(choices.begin(), choices.end(), def) == choices.end())
    throw std::logic_error(fmt::format("option --{}: default '{}' is not a choice", name, def));
  Option<Config> o =
      detail::make_option(std::move(name), field, std::move(def),
                          fmt::format("{}", fmt::join(choices, "|")), std::move(doc), &toml_string);
  o.add_to = [name = o.name, doc = o.doc, field, choices](CLI::App& app, Config& c) {
    app.add_option("--" + name, c.*field, doc)
        ->check(CLI::IsMember(choices))
        ->capture_default_str();
  };
  return o;
}

/// A flag: --name sets it, --name=false clears it.
template <typename Config>
Option<Config> flag(std::string name, bool Config::*field, bool def, std::string doc) {
  Option<Config> o =
      detail::make_option(std::move(name), field, def, "true|false", std::move(doc), &toml_bool);
  o.add_to = [name = o.name, doc = o.doc, field](CLI::App& app, Config& c) {
    app.add_flag("--" + name, c.*field, doc)->capture_default_str();
  };
  return o;
}

/// A repeatable text option, empty by default (a config file cannot tell "empty" from "not
/// given"). Each entry has at most kMaxTextLength characters; `check` throws
/// std::invalid_argument naming what else is wrong with one; `bounds` describes an entry
/// ("CHANNEL=STREAM").
template <typename Config>
Option<Config> list(std::string name, std::vector<std::string> Config::*field,
                    std::function<void(const std::string&)> check, std::string bounds,
                    std::string doc) {
  const auto format = [](const std::vector<std::string>& items) {
    std::vector<std::string> quoted;
    for (const auto& item : items) quoted.push_back(toml_string(item));
    return fmt::format("[{}]", fmt::join(quoted, ", "));
  };
  Option<Config> o = detail::make_option(std::move(name), field, std::vector<std::string>{}, bounds,
                                         std::move(doc), format);
  o.add_to = [name = o.name, doc = o.doc, field, check, bounds](CLI::App& app, Config& c) {
    const auto validator = [check](const std::string& entry) {
      try {
        check(entry);
        return std::string();
      } catch (const std::invalid_argument& e) {
        return std::string(e.what());
      }
    };
    app.add_option("--" + name, c.*field, doc)
        ->check(detail::max_length_check(kMaxTextLength))
        ->check(validator, bounds);
  };
  return o;
}

}  // namespace uvd::options
