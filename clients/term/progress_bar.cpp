/// @file The stderr progress bar.

#include "clients/term/progress_bar.h"

#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace uvd::term {

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

ProgressBar::ProgressBar(std::string label, bool enabled)
    : label_(std::move(label)),
      enabled_(enabled),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_) {}

ProgressBar::ProgressBar(std::string label, bool enabled, std::string unit, std::string rate_unit)
    : ProgressBar(std::move(label), enabled) {
  unit_ = std::move(unit);
  rate_unit_ = std::move(rate_unit);
}

void ProgressBar::update(int done, std::optional<int> total) {
  done_ = done;
  total_ = total;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  draw(false);
}

void ProgressBar::finish() {
  if (!drawn_) return;
  draw(true);
}

void ProgressBar::draw(bool final) {
  if (!enabled_) return;
  drawn_ = true;
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? done_ / seconds : 0.0;
  std::string line = fmt::format("\r{} ", label_);
  // The container's frame count is an estimate: never show more than 100 %.
  if (total_ && *total_ > 0 && !final) {
    constexpr int kWidth = 30;
    const double fraction = std::min(1.0, static_cast<double>(done_) / *total_);
    const int filled = static_cast<int>(fraction * kWidth);
    line += "[" + std::string(filled, '#') + std::string(kWidth - filled, '.') + "] ";
    line += fmt::format("{}/{} {} {:5.1f} {}", done_, *total_, unit_, rate, rate_unit_);
    if (!detail_.empty()) line += "  " + detail_;
    if (rate > 0) {
      const int eta = static_cast<int>(std::max(0, *total_ - done_) / rate + 0.5);
      line += fmt::format("  ETA {}:{:02d}", eta / 60, eta % 60);
    }
  } else {
    line += fmt::format("{} {} {:5.1f} {}  {:.1f} s", done_, unit_, rate, rate_unit_, seconds);
    if (!detail_.empty()) line += "  " + detail_;
  }
  line += "\033[K";
  if (final) line += "\n";
  std::fputs(line.c_str(), stderr);
  std::fflush(stderr);
}

}  // namespace uvd::term
