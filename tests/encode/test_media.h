#pragma once
/// @file Test media made with OpenCV: textured photo-like images and a multi-stage scene video.

#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace uvd::encode::testing {

/// A photo-like RGB image: smooth illumination, textured surfaces, sharp edges, fine
/// detail and sensor noise (exercises resampling the way a camera frame does).
cv::Mat textured_image(int width, int height, unsigned seed);

/// Frame `t` of a fixed-camera scene with three stages of `frames_per_stage` frames each: a
/// gripper travels to a block and slides it right, then opens a drawer, then lifts a ball.
/// RGB.
cv::Mat scene_frame(int t, int frames_per_stage, int width, int height);

/// Writes the scene as a video (codec by extension: .avi = MJPG, .mp4 = mp4v). Returns false
/// if OpenCV cannot open a writer for it.
bool write_scene_video(const std::string& path, int frames_per_stage, int width, int height,
                       double fps);

/// Writes the parity image set into `dir`: PNG and JPEG files of several sizes and aspect
/// ratios (landscape, portrait, smaller than the crop). Returns the paths.
std::vector<std::string> write_parity_images(const std::string& dir);

/// Where the entropy-coded data of a JPEG starts (just after its start-of-scan segment), for
/// tests that damage the scan. Throws std::invalid_argument if there is no start of scan.
std::size_t jpeg_scan_start(const std::vector<std::uint8_t>& jpeg);

}  // namespace uvd::encode::testing
