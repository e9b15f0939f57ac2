/// @file DemoRecorder.

#include "daemon/uvdd/demo_recorder.h"

#include <fmt/format.h>

#include <chrono>
#include <stdexcept>

#include "daemon/bus/bus.h"
#include "daemon/uvdd/subgoal_list.h"
#include "proto_lcm/error_code.h"

namespace uvd::uvdd {

DemoRecorder::DemoRecorder(std::string episode, DecomposeParams params, int max_frames)
    : episode_(std::move(episode)), params_(params), max_frames_(max_frames) {
  validate(params_);
}

std::optional<FrameGap> DemoRecorder::add(int frame_index, const std::string& encoder,
                                          const float* embedding, int dim,
                                          uvd::image_data_t thumbnail) {
  if (!frame_indices_.empty() && encoder != encoder_)
    throw proto::ProtocolError(
        proto::ErrorCode::kEncoderMismatch,
        fmt::format("encoder: '{}' is not the encoder of this demo's earlier frames ('{}'); "
                    "embeddings of different encoders are never mixed",
                    encoder, encoder_));
  if (!frame_indices_.empty() && dim != dim_)
    throw proto::ProtocolError(
        proto::ErrorCode::kEncoderMismatch,
        fmt::format("dim: {} is not the dim {} of this demo's earlier frames", dim, dim_));
  if (frame_index >= max_frames_)
    throw proto::ProtocolError(
        proto::ErrorCode::kDemoTooLong,
        fmt::format("frame_index: {} is beyond the longest demo uvdd records (max-demo-frames = "
                    "{}); the frame is refused",
                    frame_index, max_frames_));
  if (!frame_indices_.empty() && frame_index <= frame_indices_.back())
    throw proto::ProtocolError(
        proto::ErrorCode::kDemoOutOfOrder,
        fmt::format("frame_index: {} is not after the previous frame {} of the demo", frame_index,
                    frame_indices_.back()));
  if (missing_.contains(frame_index))
    throw proto::ProtocolError(
        proto::ErrorCode::kDemoOutOfOrder,
        fmt::format("frame_index: {} was already reported missing", frame_index));
  std::optional<FrameGap> gap;
  if (next_index_ < frame_index) {
    // Indices already known missing (dropped or rejected) are not news.
    if (auto added = missing_.add(next_index_, frame_index - 1))
      gap = FrameGap{added->first, added->last};
  }
  next_index_ = frame_index + 1;
  encoder_ = encoder;
  dim_ = dim;
  embeddings_.insert(embeddings_.end(), embedding, embedding + dim_);
  frame_indices_.push_back(frame_index);
  thumbnail_bytes_ += static_cast<std::int64_t>(thumbnail.data.size());
  thumbnails_.push_back(std::move(thumbnail));
  return gap;
}

void DemoRecorder::mark_missing(int frame_index, bool dropped) {
  if (frame_index < 0 || frame_index >= max_frames_) return;
  if (missing_.add(frame_index) && dropped) ++dropped_;
}

std::optional<FrameGap> DemoRecorder::close(int num_frames) {
  int last_known = next_index_ - 1;
  if (!missing_.empty()) last_known = std::max(last_known, missing_.max());
  const int end = std::min(num_frames, max_frames_);
  if (last_known + 1 >= end) return std::nullopt;
  missing_.add(last_known + 1, end - 1);
  return FrameGap{last_known + 1, end - 1};
}

std::int64_t DemoRecorder::memory_bytes() const {
  return static_cast<std::int64_t>(sizeof(float) * embeddings_.size() +
                                   sizeof(int) * frame_indices_.size() +
                                   sizeof(uvd::image_data_t) * thumbnails_.size()) +
         thumbnail_bytes_;
}

double DemoRecorder::missing_fraction() const {
  const double expected = static_cast<double>(missing_.count()) + num_frames();
  return expected > 0 ? static_cast<double>(missing_.count()) / expected : 0.0;
}

uvd::subgoals_t DemoRecorder::subgoals(bool final) const {
  if (frame_indices_.empty())
    throw proto::ProtocolError(proto::ErrorCode::kEmptyDemo, "demo: no frame was embedded");
  const Eigen::Map<const Embeddings> matrix(embeddings_.data(), num_frames(), dim_);
  const auto start = std::chrono::steady_clock::now();
  std::vector<int> rows;
  try {
    rows = decompose(matrix, params_);
  } catch (const std::invalid_argument& e) {
    // The parameters were validated on construction and there are frames, so what the core
    // rejects is the embeddings themselves (a non-finite or too large value).
    throw proto::ProtocolError(proto::ErrorCode::kBadEmbedding, e.what());
  }
  const double elapsed_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  uvd::subgoals_t out = subgoal_list(record(rows, 0));
  out.utime = bus::now_utime();
  out.is_final = final;
  out.stored = false;
  out.num_dropped = dropped_;
  out.decompose_ms = elapsed_ms;
  return out;
}

uvd::task_t DemoRecorder::task(const uvd::subgoals_t& final_subgoals,
                               std::int64_t created_utime) const {
  return record(final_subgoals.subgoals, created_utime);
}

uvd::task_t DemoRecorder::record(const std::vector<int>& rows, std::int64_t created_utime) const {
  uvd::task_t t{};
  t.created_utime = created_utime;
  t.id = episode_;
  t.encoder = encoder_;
  t.min_interval = params_.min_interval;
  t.gamma = params_.gamma;
  t.window = params_.window.value_or(0);
  t.normalize = params_.normalize;
  t.num_frames = num_frames();
  t.dim = dim_;
  t.embeddings.reserve(frame_indices_.size());
  for (int r = 0; r < num_frames(); ++r)
    t.embeddings.emplace_back(embeddings_.begin() + static_cast<std::ptrdiff_t>(r) * dim_,
                              embeddings_.begin() + static_cast<std::ptrdiff_t>(r + 1) * dim_);
  t.frame_indices = frame_indices_;
  t.labels = relabel(rows, num_frames());
  t.num_subgoals = static_cast<int>(rows.size());
  t.subgoals = rows;
  t.budgets = budgets(rows);
  for (const int row : rows) t.thumbnails.push_back(thumbnails_[row]);
  t.missing_frames = missing_.indices();
  t.num_missing = static_cast<int>(t.missing_frames.size());
  return t;
}

}  // namespace uvd::uvdd
