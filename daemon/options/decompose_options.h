#pragma once
/// @file The decomposition options (min-interval, gamma, window, normalize) with the defaults
/// and bounds of the core's DecomposeParams, so uvdd, uvd and uvd-sim declare them alike.

#include "daemon/core/decompose.h"
#include "daemon/options/option.h"

namespace uvd::options {

/// Where a program's Config keeps the decomposition parameters (window 0 = none).
template <typename Config>
struct DecomposeFields {
  int Config::*min_interval;  ///< m.
  double Config::*gamma;      ///< RBF bandwidth.
  int Config::*window;        ///< W, 0 = the whole prefix.
  bool Config::*normalize;    ///< Normalise each distance curve.
};

/// The four options, bound to `fields`: min-interval, gamma, window, normalize.
template <typename Config>
OptionTable<Config> decompose_options(const DecomposeFields<Config>& fields) {
  const DecomposeParams defaults;
  constexpr auto m = DecomposeParams::kMinIntervalRange;
  constexpr auto g = DecomposeParams::kGammaRange;
  constexpr auto w = DecomposeParams::kWindowRange;
  static_assert(w.lo == 1, "window 0 stands for 'not set', so set windows must start at 1");
  return {
      number("min-interval", fields.min_interval, defaults.min_interval, m.lo, m.hi,
             "decomposition: minimal frames between subgoals (m)"),
      number("gamma", fields.gamma, defaults.gamma, g.lo, g.hi,
             "decomposition: RBF bandwidth of the smoother, 1/frame^2"),
      number("window", fields.window, defaults.window.value_or(0), 0, w.hi,
             "decomposition: look back at most this many frames per iteration (W; 0 = the whole "
             "prefix)"),
      flag("normalize", fields.normalize, defaults.normalize,
           "decomposition: divide each distance curve by its value at the segment start"),
  };
}

/// The core's parameters from a Config's decomposition fields.
template <typename Config>
DecomposeParams decompose_params(const Config& config, const DecomposeFields<Config>& fields) {
  DecomposeParams params;
  params.min_interval = config.*fields.min_interval;
  params.gamma = config.*fields.gamma;
  if (config.*fields.window > 0) params.window = config.*fields.window;
  params.normalize = config.*fields.normalize;
  return params;
}

}  // namespace uvd::options
