/// @file Frame selection.

#include "clients/cli/frame_selection.h"

#include <fmt/format.h>

#include <stdexcept>

#include "clients/cli/commands.h"
#include "clients/cli/timecode.h"

namespace uvd::cli {
namespace {

// Tolerance for frame times read from containers (rounded to the microsecond or so).
constexpr double kTimeSlack = 1e-6;

bool before_start(const FrameSelection& s, double t) {
  return s.start_s && t < *s.start_s - kTimeSlack;
}
bool at_or_after_end(const FrameSelection& s, double t) {
  return s.end_s && t >= *s.end_s - kTimeSlack;
}

[[noreturn]] void no_time(const FrameSelection& s, int index) {
  throw InputError(fmt::format(
      "{}: frame {} has no time: give --fps (a frames folder, embeddings without a frame rate)",
      s.start_s ? "--start" : "--end", index));
}

class SelectedSource : public encode::FrameSource {
 public:
  SelectedSource(std::unique_ptr<encode::FrameSource> source, FrameSelection selection,
                 bool with_skip, std::shared_ptr<FrameTimes> times)
      : source_(std::move(source)),
        selection_(selection),
        with_skip_(with_skip),
        times_(std::move(times)) {}

  std::optional<encode::Frame> next() override {
    while (!done_) {
      std::optional<encode::Frame> frame = source_->next();
      if (!frame) break;
      if (selection_.has_range()) {
        if (!frame->time_s) no_time(selection_, frame->index);
        if (before_start(selection_, *frame->time_s)) continue;
        if (at_or_after_end(selection_, *frame->time_s)) break;
      }
      if (times_) (*times_)[frame->index] = frame->time_s;
      const bool keep = !with_skip_ || in_range_ % (selection_.skip + 1) == 0;
      ++in_range_;
      if (keep) return frame;
    }
    done_ = true;
    return std::nullopt;
  }
  std::optional<double> fps() const override { return source_->fps(); }
  // Unknown in advance once frames are left out (a progress bar without a total).
  std::optional<int> frame_count() const override {
    return selection_.active() ? std::nullopt : source_->frame_count();
  }
  const std::string& description() const override { return source_->description(); }

 private:
  std::unique_ptr<encode::FrameSource> source_;
  FrameSelection selection_;
  bool with_skip_;
  std::shared_ptr<FrameTimes> times_;
  int in_range_ = 0;
  bool done_ = false;
};

}  // namespace

void add_frame_selection_options(CLI::App* command, FrameSelectionOptions& options) {
  command->add_option("--start", options.start,
                      "Decompose from this time on: seconds (12.5) or HH:MM:SS.mmm");
  command->add_option("--end", options.end,
                      "Decompose frames before this time: seconds (12.5) or HH:MM:SS.mmm");
  command
      ->add_option("--frame-skip", options.frame_skip,
                   "Skip N frames after each decomposed one (--min-interval counts kept frames)")
      ->capture_default_str()
      ->check(CLI::Range(0, 1'000'000));
}

FrameSelection parse_frame_selection(const FrameSelectionOptions& options) {
  FrameSelection s;
  s.skip = options.frame_skip;
  try {
    if (!options.start.empty()) s.start_s = parse_time(options.start);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--start: ") + e.what());
  }
  try {
    if (!options.end.empty()) s.end_s = parse_time(options.end);
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--end: ") + e.what());
  }
  if (s.start_s && s.end_s && *s.end_s <= *s.start_s)
    throw InputError(fmt::format("--end: {} is not after --start {}", options.end, options.start));
  return s;
}

std::unique_ptr<encode::FrameSource> select_frames(std::unique_ptr<encode::FrameSource> source,
                                                   const FrameSelection& selection, bool with_skip,
                                                   std::shared_ptr<FrameTimes> times) {
  if (!selection.active() && !times) return source;
  return std::make_unique<SelectedSource>(std::move(source), selection, with_skip,
                                          std::move(times));
}

std::vector<int> selected_rows(int num_rows, const std::vector<std::optional<double>>& times,
                               double fps, const FrameSelection& selection) {
  std::vector<int> rows;
  int in_range = 0;
  for (int i = 0; i < num_rows; ++i) {
    if (selection.has_range()) {
      std::optional<double> t;
      if (static_cast<std::size_t>(i) < times.size()) t = times[i];
      if (!t && fps > 0) t = i / fps;
      if (!t) no_time(selection, i);
      if (before_start(selection, *t)) continue;
      if (at_or_after_end(selection, *t)) break;
    }
    if (in_range++ % (selection.skip + 1) == 0) rows.push_back(i);
  }
  if (rows.empty())
    throw InputError(selection.start_s ? "--start: no frame in the range --start .. --end"
                                       : "--end: no frame before --end");
  return rows;
}

}  // namespace uvd::cli
