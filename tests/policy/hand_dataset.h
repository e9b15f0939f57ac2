#pragma once
/// @file A dataset written by hand, as a lab would (no simulator): episode folders with frames
/// (PNG, JPEG or an MPEG-4 video) or stored embeddings, actions.npy, proprio.npy and meta.json.
/// The .npy files are written here, byte by byte as NumPy's format says, not by the project's own
/// writer: the reader under test meets files it did not make.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "clients/policy/demo_dataset.h"

namespace uvd::policy::testing {

namespace fs = std::filesystem;

/// A fresh temporary folder, removed with the object.
struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

/// How an episode's frames are stored.
enum class Frames { kPng, kJpg, kVideo, kNone };

/// T x N float32 values that differ per row and column.
inline FrameMatrix ramp(int rows, int cols, float scale = 0.01f) {
  FrameMatrix m(rows, cols);
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) m(r, c) = scale * static_cast<float>(r + c);
  return m;
}

/// Writes a C-order .npy (format 1.0) of `count` items of `descr` ("<f4", "<f8", "<i8", ...).
inline void write_npy(const fs::path& path, const std::string& descr, const void* data,
                      std::size_t item_size, const std::vector<std::size_t>& shape) {
  std::string dims;
  std::size_t count = 1;
  for (std::size_t n : shape) {
    dims += std::to_string(n) + ",";
    count *= n;
  }
  if (shape.size() > 1) dims.pop_back();  // (12, 7) but (12,)
  std::string header =
      "{'descr': '" + descr + "', 'fortran_order': False, 'shape': (" + dims + "), }";
  header.append(63 - (10 + header.size()) % 64, ' ');  // the total a multiple of 64
  header.push_back('\n');
  std::ofstream out(path, std::ios::binary);
  out.write("\x93NUMPY\x01\x00", 8);
  const char length[2] = {static_cast<char>(header.size() & 0xff),
                          static_cast<char>(header.size() >> 8)};
  out.write(length, 2);
  out << header;
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(count * item_size));
}

/// Writes `m` as a T x N float32 .npy.
inline void write_matrix(const fs::path& path, const FrameMatrix& m) {
  write_npy(path, "<f4", m.data(), 4,
            {static_cast<std::size_t>(m.rows()), static_cast<std::size_t>(m.cols())});
}

/// A 32 x 24 frame whose colour moves with t.
inline cv::Mat frame_bgr(int t) {
  cv::Mat frame(24, 32, CV_8UC3, cv::Scalar(10 + 7 * t, 200 - 5 * t, 60));
  cv::rectangle(frame, {t % 28, 4}, {t % 28 + 4, 12}, cv::Scalar(255, 255, 255), cv::FILLED);
  return frame;
}

/// Writes episode DIR/NAME: T frames as `frames`, actions.npy (T x A), proprio.npy (T x P) and,
/// unless `meta` is null, meta.json.
inline void write_hand_episode(const fs::path& dir, const std::string& name, int steps,
                               int action_dim, int proprio_dim, Frames frames,
                               const nlohmann::json& meta = nullptr) {
  const fs::path root = dir / name;
  fs::create_directories(root);
  if (frames == Frames::kPng || frames == Frames::kJpg) {
    fs::create_directories(root / "frames");
    for (int t = 0; t < steps; ++t) {
      char file[32];
      std::snprintf(file, sizeof(file), "%06d.%s", t, frames == Frames::kPng ? "png" : "jpg");
      cv::imwrite((root / "frames" / file).string(), frame_bgr(t));
    }
  } else if (frames == Frames::kVideo) {
    cv::VideoWriter writer((root / "video.mp4").string(), cv::CAP_FFMPEG,
                           cv::VideoWriter::fourcc('m', 'p', '4', 'v'), 10, cv::Size(32, 24));
    for (int t = 0; t < steps; ++t) writer.write(frame_bgr(t));
  }
  write_matrix(root / "actions.npy", ramp(steps, action_dim));
  write_matrix(root / "proprio.npy", ramp(steps, proprio_dim, 0.1f));
  if (!meta.is_null()) std::ofstream(root / "meta.json") << meta.dump(2);
}

}  // namespace uvd::policy::testing
