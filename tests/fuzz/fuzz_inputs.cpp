/// @file Test images and valid messages for the fuzz targets and the seed corpus.

#include "tests/fuzz/fuzz_inputs.h"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "daemon/uvdd/task_store.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/task_file.h"

namespace uvd::fuzz {

cv::Mat test_image(int width, int height, int seed) {
  cv::Mat rgb(height, width, CV_8UC3);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      rgb.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<std::uint8_t>(x * 255 / width),
                    static_cast<std::uint8_t>(y * 255 / height), static_cast<std::uint8_t>(seed));
  const int side = std::max(2, width / 4);
  const int left = (seed * 7) % std::max(1, width - side);
  cv::rectangle(rgb, cv::Rect(left, height / 4, side, side), cv::Scalar(250, 30, 30), cv::FILLED);
  return rgb;
}

uvd::task_t test_task(encode::Encoder& encoder, const std::string& id, int frames) {
  uvd::task_t task{};
  task.created_utime = 1;
  task.id = id;
  task.encoder = encoder.fingerprint();
  task.min_interval = 1;
  task.gamma = 0.08;
  task.window = 0;
  task.normalize = false;
  task.num_frames = frames;
  task.dim = encoder.dim();
  std::vector<cv::Mat> images;
  for (int t = 0; t < frames; ++t) images.push_back(test_image(32, 24, 40 * t));
  const Embeddings embeddings = encoder.encode(images);
  for (int t = 0; t < frames; ++t) {
    task.embeddings.emplace_back(embeddings.row(t).data(), embeddings.row(t).data() + task.dim);
    task.frame_indices.push_back(t);
    task.labels.push_back(t < frames / 2 ? 0 : 1);
  }
  task.num_subgoals = 2;
  task.subgoals = {frames / 2 - 1, frames - 1};
  task.budgets = {frames / 2, frames - frames / 2};
  for (int k : task.subgoals) task.thumbnails.push_back(proto::thumbnail(images[k], 16));
  task.num_missing = 0;
  proto::validate_task(task);
  return task;
}

uvd::frame_t frame_message(const std::string& stream, const std::string& episode, int index,
                           std::int8_t role, const cv::Mat& rgb, std::int8_t encoding) {
  uvd::frame_t frame{};
  frame.utime = 1000 + index;
  frame.stream = stream;
  frame.episode = episode;
  frame.frame_index = index;
  frame.role = role;
  frame.image = proto::encode(rgb, encoding, 80);
  return frame;
}

uvd::control_t control_message(const std::string& stream, std::int8_t command,
                               const std::string& episode, const std::string& task_id) {
  uvd::control_t control{};
  control.utime = 1;
  control.stream = stream;
  control.command = command;
  control.episode = episode;
  control.num_frames = -1;
  control.task_id = task_id;
  return control;
}

bot_core::image_t bot_core_message(const cv::Mat& rgb, std::int32_t pixelformat, int metadata) {
  bot_core::image_t image{};
  image.utime = 1;
  image.width = rgb.cols;
  image.height = rgb.rows;
  image.pixelformat = pixelformat;
  cv::Mat pixels;
  switch (pixelformat) {
    case bot_core::image_t::PIXEL_FORMAT_MJPEG: {
      cv::Mat bgr;
      cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
      cv::imencode(".jpg", bgr, image.data);
      image.row_stride = 0;
      break;
    }
    case bot_core::image_t::PIXEL_FORMAT_BGR:
      cv::cvtColor(rgb, pixels, cv::COLOR_RGB2BGR);
      break;
    case bot_core::image_t::PIXEL_FORMAT_GRAY:
      cv::cvtColor(rgb, pixels, cv::COLOR_RGB2GRAY);
      break;
    default:
      pixels = rgb.clone();
      break;
  }
  if (!pixels.empty()) {
    image.row_stride = static_cast<int>(pixels.step[0]);
    image.data.assign(pixels.data, pixels.data + pixels.total() * pixels.elemSize());
  }
  image.size = static_cast<int>(image.data.size());
  for (int k = 0; k < metadata; ++k) {
    bot_core::image_metadata_t entry{};
    entry.key = "key" + std::to_string(k);
    entry.value = {1, 2, 3};
    entry.n = 3;
    image.metadata.push_back(entry);
  }
  image.nmetadata = static_cast<int>(image.metadata.size());
  return image;
}

}  // namespace uvd::fuzz
