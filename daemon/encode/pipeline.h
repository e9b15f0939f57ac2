#pragma once
/// @file Encoding a whole frame source, with decoding and preprocessing overlapping inference.

#include <functional>
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "daemon/core/embeddings.h"
#include "daemon/encode/encoder.h"
#include "daemon/encode/frame_source.h"

namespace uvd::encode {

/// What encode_source() returns.
struct EncodedFrames {
  Embeddings embeddings;                     ///< L x D, one row per frame.
  std::vector<std::optional<double>> times;  ///< Per-frame time in seconds, when known.
  std::vector<int> indices;                  ///< Per-frame Frame::index (position in the source).
  std::vector<cv::Mat> thumbnails;           ///< RGB thumbnails if requested, else empty.
  double load_ms = 0;    ///< Time the reader thread spent decoding and preprocessing.
  double encode_ms = 0;  ///< Time spent in inference.
  double wall_ms = 0;    ///< Elapsed time of the whole call (less than the sum: overlap).
};

/// Options of encode_source().
struct PipelineOptions {
  /// Keep an RGB thumbnail of every frame, longer side at most this many pixels (0 = none).
  int thumbnail_side = 0;
  /// Called after each batch with (frames done, frames expected if known).
  std::function<void(int, std::optional<int>)> progress;
};

/// Reads every frame of `source`, embeds it with `encoder`. A reader thread decodes and
/// preprocesses batch k+1 while the calling thread runs inference on batch k. Errors from
/// either side (proto::DecodeError, std::invalid_argument) are rethrown here; an empty source
/// throws proto::DecodeError.
EncodedFrames encode_source(FrameSource& source, Encoder& encoder,
                            const PipelineOptions& options = {});

/// A thumbnail whose longer side is at most `side` pixels (area interpolation).
cv::Mat make_thumbnail(const cv::Mat& rgb, int side);

}  // namespace uvd::encode
