#pragma once
/// @file `uvd decompose --split-video DIR` and `--save-images N`: one clip and N still images
/// per subgoal segment, as PySceneDetect's split-video and save-images.

#include <string>
#include <vector>

#include "daemon/encode/frame_source.h"

namespace uvd::cli {

/// The source frames of one segment, both ends included.
struct SegmentRange {
  int first_frame = 0;
  int last_frame = 0;
};

/// What to write.
struct SegmentFilesOptions {
  std::string split_dir;   ///< --split-video DIR ("" = no clips).
  int num_images = 0;      ///< --save-images N (0 = none).
  std::string images_dir;  ///< Where the images go.
  std::string stem;        ///< File names start with it: STEM-segment-000.mp4.
  double fps = 0;          ///< Frame rate of the clips (> 0 when split_dir is set).
};

/// What was written.
struct SegmentFiles {
  std::vector<std::string> clips;  ///< One per segment.
  struct Image {
    int segment = 0;
    int frame = 0;
    std::string path;
  };
  std::vector<Image> images;  ///< N per segment, in order.
};

/// The frames of segment k: from the one after subgoal k - 1 (from `first_frame` for k = 0)
/// to subgoal k, in source frames (`subgoal_frames`).
std::vector<SegmentRange> segment_ranges(const std::vector<int>& subgoal_frames, int first_frame);

/// Which frames of `range` the N images show: first, middle, last for N = 3; evenly spread
/// (the middle one for N = 1), never past the range.
std::vector<int> image_frames(const SegmentRange& range, int num_images);

/// Reads `source` (every frame of the ranges, in order) once and writes the clips (MPEG-4
/// through OpenCV's FFmpeg writer) and JPEG images. Throws InputError naming --split-video or
/// --save-images if a folder or file cannot be written.
SegmentFiles write_segment_files(encode::FrameSource& source,
                                 const std::vector<SegmentRange>& ranges,
                                 const SegmentFilesOptions& options);

}  // namespace uvd::cli
