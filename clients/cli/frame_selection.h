#pragma once
/// @file Which frames of a source are decomposed: --start / --end (a time range) and
/// --frame-skip (every N+1-th frame), as PySceneDetect's `time` and `--frame-skip`.

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "daemon/encode/frame_source.h"

namespace uvd::cli {

/// The options as given.
struct FrameSelectionOptions {
  std::string start;   ///< --start TIME ("" = the first frame)
  std::string end;     ///< --end TIME ("" = the last frame)
  int frame_skip = 0;  ///< --frame-skip N
};

/// Registers --start, --end and --frame-skip on `command`.
void add_frame_selection_options(CLI::App* command, FrameSelectionOptions& options);

/// The selection: frames with start_s <= time < end_s, then every (skip + 1)-th of those.
struct FrameSelection {
  std::optional<double> start_s;  ///< Seconds.
  std::optional<double> end_s;    ///< Seconds, after start_s.
  int skip = 0;                   ///< Frames skipped after each kept one.
  /// True if a time range is given (frames then need times).
  bool has_range() const { return start_s || end_s; }
  /// True if it keeps anything but every frame.
  bool active() const { return has_range() || skip > 0; }
};

/// Parses the options; throws InputError naming --start / --end and the reason.
FrameSelection parse_frame_selection(const FrameSelectionOptions& options);

/// Time of each source frame in the range (kept or skipped), by Frame::index.
using FrameTimes = std::map<int, std::optional<double>>;

/// `source` with only the selected frames (`with_skip` false: the whole time range, every
/// frame of it). Frame::index stays the position in `source`. Reading stops at the first frame
/// at or after end_s. A frame without a time under a time range throws InputError. If `times`
/// is given, every frame of the range read is noted in it, skipped or not.
std::unique_ptr<encode::FrameSource> select_frames(std::unique_ptr<encode::FrameSource> source,
                                                   const FrameSelection& selection,
                                                   bool with_skip = true,
                                                   std::shared_ptr<FrameTimes> times = nullptr);

/// The rows of a sequence of `num_rows` frames that `selection` keeps, where row i's time is
/// times[i] if known, else i / fps (fps <= 0: unknown). Throws InputError if a time is needed
/// but unknown, or if nothing is kept.
std::vector<int> selected_rows(int num_rows, const std::vector<std::optional<double>>& times,
                               double fps, const FrameSelection& selection);

}  // namespace uvd::cli
