/// @file Clips and still images of the segments.

#include "clients/cli/segment_files.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "clients/cli/commands.h"

namespace uvd::cli {
namespace {

void make_dir(const std::string& option, const std::string& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir))
    throw InputError(fmt::format("{}: cannot make the folder '{}'{}", option, dir,
                                 error ? ": " + error.message() : ""));
}

}  // namespace

std::vector<SegmentRange> segment_ranges(const std::vector<int>& subgoal_frames, int first_frame) {
  std::vector<SegmentRange> ranges;
  int start = first_frame;
  for (const int g : subgoal_frames) {
    ranges.push_back({start, g});
    start = g + 1;
  }
  return ranges;
}

std::vector<int> image_frames(const SegmentRange& range, int num_images) {
  std::vector<int> frames;
  const int length = range.last_frame - range.first_frame + 1;
  for (int i = 0; i < num_images; ++i) {
    const double position = num_images == 1 ? (length - 1) / 2.0
                                            : static_cast<double>(i) * (length - 1) /
                                                  static_cast<double>(num_images - 1);
    frames.push_back(range.first_frame + static_cast<int>(std::floor(position + 0.5)));
  }
  return frames;
}

SegmentFiles write_segment_files(encode::FrameSource& source,
                                 const std::vector<SegmentRange>& ranges,
                                 const SegmentFilesOptions& options) {
  SegmentFiles files;
  const bool split = !options.split_dir.empty();
  if (split) make_dir("--split-video", options.split_dir);
  if (options.num_images > 0) make_dir("--save-images", options.images_dir);

  std::size_t k = 0;  // the segment of the frames being read
  cv::VideoWriter writer;
  cv::Size clip_size;
  std::vector<int> wanted;  // image frames of segment k not yet written
  std::size_t image_number = 0;
  const auto open_segment = [&](std::size_t segment) {
    writer.release();
    wanted = options.num_images > 0 ? image_frames(ranges[segment], options.num_images)
                                    : std::vector<int>{};
    image_number = 0;
  };
  if (!ranges.empty()) open_segment(0);
  while (std::optional<encode::Frame> frame = source.next()) {
    while (k < ranges.size() && frame->index > ranges[k].last_frame) {
      if (++k < ranges.size()) open_segment(k);
    }
    if (k >= ranges.size()) break;
    if (frame->index < ranges[k].first_frame) continue;
    cv::Mat bgr;
    cv::cvtColor(frame->rgb, bgr, cv::COLOR_RGB2BGR);
    if (split) {
      if (!writer.isOpened()) {
        const std::string path = (std::filesystem::path(options.split_dir) /
                                  fmt::format("{}-segment-{:03d}.mp4", options.stem, k))
                                     .string();
        clip_size = bgr.size();
        if (!writer.open(path, cv::CAP_FFMPEG, cv::VideoWriter::fourcc('m', 'p', '4', 'v'),
                         options.fps, clip_size))
          throw InputError("--split-video: OpenCV's FFmpeg writer cannot write '" + path + "'");
        files.clips.push_back(path);
      }
      if (bgr.size() != clip_size) cv::resize(bgr, bgr, clip_size, 0, 0, cv::INTER_AREA);
      writer.write(bgr);
    }
    // A frame missing from the source (a gap in a logged demo) is stood in for by the next.
    while (image_number < wanted.size() && frame->index >= wanted[image_number]) {
      const std::string path =
          (std::filesystem::path(options.images_dir) /
           fmt::format("{}-segment-{:03d}-{:02d}.jpg", options.stem, k, image_number))
              .string();
      if (!cv::imwrite(path, bgr)) throw InputError("--save-images: cannot write '" + path + "'");
      files.images.push_back({static_cast<int>(k), frame->index, path});
      ++image_number;
    }
  }
  writer.release();
  return files;
}

}  // namespace uvd::cli
