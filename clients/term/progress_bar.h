#pragma once
/// @file A one-line progress bar on stderr (frames, frames/s, ETA), only on a terminal.

#include <chrono>
#include <optional>
#include <string>

namespace uvd::term {

/// Redraws one stderr line; does nothing unless enabled (see stderr_is_terminal()).
class ProgressBar {
 public:
  /// `label` prefixes the line, e.g. "encode".
  ProgressBar(std::string label, bool enabled);
  /// Counts `unit` (e.g. "steps") at `rate_unit` (e.g. "steps/s") instead of frames at fps.
  ProgressBar(std::string label, bool enabled, std::string unit, std::string rate_unit);
  /// Text shown after the counts from the next redraw on, e.g. "loss 0.0123".
  void set_detail(std::string detail) { detail_ = std::move(detail); }
  /// Shows `done` of `total` (total unknown: no bar, no ETA). Redraws at most 10 times a second.
  void update(int done, std::optional<int> total);
  /// Draws the final state and ends the line.
  void finish();

 private:
  void draw(bool final);

  std::string label_;
  bool enabled_;
  std::string unit_ = "frames";
  std::string rate_unit_ = "fps";
  std::string detail_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
  int done_ = 0;
  std::optional<int> total_;
  bool drawn_ = false;
};

/// True if stderr is a terminal.
bool stderr_is_terminal();

}  // namespace uvd::term
