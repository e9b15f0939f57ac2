/// @file The two-stage encode pipeline: a reader thread feeding a bounded queue of batches.

#include "daemon/encode/pipeline.h"

#include <fmt/format.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <thread>

namespace uvd::encode {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// A batch of preprocessed frames.
struct Batch {
  std::vector<cv::Mat> inputs;
  std::vector<std::optional<double>> times;
  std::vector<int> indices;
  std::vector<cv::Mat> thumbnails;
};

/// Single-producer single-consumer queue holding at most `capacity` batches.
class BatchQueue {
 public:
  explicit BatchQueue(std::size_t capacity) : capacity_(capacity) {}

  // Returns false if the consumer has stopped.
  bool push(Batch batch) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return stopped_ || queue_.size() < capacity_; });
    if (stopped_) return false;
    queue_.push_back(std::move(batch));
    changed_.notify_all();
    return true;
  }
  // nullopt when the producer is done and the queue is drained.
  std::optional<Batch> pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return finished_ || !queue_.empty(); });
    if (queue_.empty()) return std::nullopt;
    Batch batch = std::move(queue_.front());
    queue_.pop_front();
    changed_.notify_all();
    return batch;
  }
  void finish(std::exception_ptr error) {
    std::lock_guard<std::mutex> lock(mutex_);
    finished_ = true;
    error_ = error;
    changed_.notify_all();
  }
  void stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    stopped_ = true;
    changed_.notify_all();
  }
  std::exception_ptr error() {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }

 private:
  std::size_t capacity_;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Batch> queue_;
  bool finished_ = false;
  bool stopped_ = false;
  std::exception_ptr error_;
};

}  // namespace

cv::Mat make_thumbnail(const cv::Mat& rgb, int side) {
  const double scale = std::min(1.0, static_cast<double>(side) / std::max(rgb.cols, rgb.rows));
  if (scale >= 1.0) return rgb.clone();
  cv::Mat out;
  cv::resize(rgb, out,
             {std::max(1, static_cast<int>(rgb.cols * scale + 0.5)),
              std::max(1, static_cast<int>(rgb.rows * scale + 0.5))},
             0, 0, cv::INTER_AREA);
  return out;
}

EncodedFrames encode_source(FrameSource& source, Encoder& encoder, const PipelineOptions& options) {
  const auto wall_start = Clock::now();
  EncodedFrames result;
  BatchQueue queue(2);
  double load_ms = 0;

  std::thread reader([&] {
    std::exception_ptr error;
    try {
      bool more = true;
      while (more) {
        const auto start = Clock::now();
        Batch batch;
        while (static_cast<int>(batch.inputs.size()) < encoder.batch_size()) {
          std::optional<Frame> frame = source.next();
          if (!frame) {
            more = false;
            break;
          }
          batch.inputs.push_back(encoder.preprocess(frame->rgb));
          batch.times.push_back(frame->time_s);
          batch.indices.push_back(frame->index);
          if (options.thumbnail_side > 0)
            batch.thumbnails.push_back(make_thumbnail(frame->rgb, options.thumbnail_side));
        }
        load_ms += ms_since(start);
        if (!batch.inputs.empty() && !queue.push(std::move(batch))) break;
      }
    } catch (...) {
      error = std::current_exception();
    }
    queue.finish(error);
  });

  std::vector<Embeddings> parts;
  int done = 0;
  std::exception_ptr consumer_error;
  try {
    while (std::optional<Batch> batch = queue.pop()) {
      const auto start = Clock::now();
      parts.push_back(encoder.embed(batch->inputs));
      result.encode_ms += ms_since(start);
      done += static_cast<int>(batch->inputs.size());
      for (auto& t : batch->times) result.times.push_back(t);
      for (const int i : batch->indices) result.indices.push_back(i);
      for (auto& t : batch->thumbnails) result.thumbnails.push_back(std::move(t));
      if (options.progress) options.progress(done, source.frame_count());
    }
  } catch (...) {
    consumer_error = std::current_exception();
    queue.stop();
  }
  reader.join();
  if (consumer_error) std::rethrow_exception(consumer_error);
  if (auto error = queue.error()) std::rethrow_exception(error);
  if (done == 0) throw proto::DecodeError(fmt::format("{}: no frames", source.description()));

  result.embeddings.resize(done, encoder.dim());
  Eigen::Index row = 0;
  for (const auto& part : parts) {
    result.embeddings.middleRows(row, part.rows()) = part;
    row += part.rows();
  }
  result.load_ms = load_ms;
  result.wall_ms = ms_since(wall_start);
  return result;
}

}  // namespace uvd::encode
