/// @file The wire checks: a reader over LCM's big-endian encoding that only looks.

#include "proto_lcm/wire_check.h"

#include <fmt/format.h>

#include <stdexcept>
#include <string_view>

namespace uvd::proto {
namespace {

// LCM puts an 8-byte type fingerprint before a top-level message.
constexpr std::size_t kFingerprintBytes = 8;
// The smallest encodings of the repeated structs: image_data_t is encoding, width, height,
// row_stride and size; image_metadata_t a string (length and its NUL) and n.
constexpr std::size_t kMinImageData = 1 + 4 * 4;
constexpr std::size_t kMinImageMetadata = 4 + 1 + 4;
// stream_status_t: three strings, role, five counters, queue_depth, three doubles, two int32 and
// two doubles.
constexpr std::size_t kMinStreamStatus = 3 * 5 + 1 + 5 * 8 + 4 + 3 * 8 + 2 * 4 + 2 * 8;
// task_info_t: two strings, dim, num_frames, created_utime, num_subgoals.
constexpr std::size_t kMinTaskInfo = 2 * 5 + 4 + 4 + 8 + 4;
// A subgoal of subgoals_t: its row, frame and budget, and a thumbnail.
constexpr std::size_t kMinSubgoal = 3 * 4 + kMinImageData;

struct Malformed : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class WireReader {
 public:
  WireReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  void skip(std::size_t bytes, std::string_view field) {
    if (bytes > left())
      throw Malformed(fmt::format("{}: the message ends {} byte(s) early", field, bytes - left()));
    pos_ += bytes;
  }
  std::int32_t int32(std::string_view field) {
    skip(4, field);
    const std::uint8_t* p = data_ + pos_ - 4;
    return static_cast<std::int32_t>(static_cast<std::uint32_t>(p[0]) << 24 |
                                     static_cast<std::uint32_t>(p[1]) << 16 |
                                     static_cast<std::uint32_t>(p[2]) << 8 | p[3]);
  }
  void string(std::string_view field) {
    const std::int32_t length = int32(field);  // including the terminating NUL
    if (length < 1) throw Malformed(fmt::format("{}: string length {} is not >= 1", field, length));
    skip(static_cast<std::size_t>(length), field);
  }
  // A declared element count, checked against what is left at `min_bytes` per element.
  std::int32_t count(std::string_view field, std::size_t min_bytes) {
    const std::int32_t n = int32(field);
    if (n < 0) throw Malformed(fmt::format("{}: {} is negative", field, n));
    if (static_cast<std::uint64_t>(n) * min_bytes > left())
      throw Malformed(
          fmt::format("{}: declares {} element(s) of at least {} byte(s), but only {} "
                      "byte(s) follow",
                      field, n, min_bytes, left()));
    return n;
  }
  // `n` elements of `element_bytes` each.
  void elements(std::int32_t n, std::size_t element_bytes, std::string_view field) {
    std::size_t bytes = 0;
    if (__builtin_mul_overflow(static_cast<std::size_t>(n), element_bytes, &bytes))
      throw Malformed(
          fmt::format("{}: {} element(s) of {} byte(s) overflow", field, n, element_bytes));
    skip(bytes, field);
  }
  // A declared dimension, which must not be negative (it is checked against the bytes where the
  // rows it sizes are read).
  std::int32_t dimension(std::string_view field) {
    const std::int32_t n = int32(field);
    if (n < 0) throw Malformed(fmt::format("{}: {} is negative", field, n));
    return n;
  }
  // A byte array: its count, then the bytes.
  void bytes(std::string_view field) { skip(static_cast<std::size_t>(count(field, 1)), field); }
  std::size_t left() const { return size_ - pos_; }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

void image_data(WireReader& r, const std::string& prefix) {
  r.skip(1 + 3 * 4, prefix + "encoding/width/height/row_stride");
  r.bytes(prefix + "size");
}

template <typename Walk>
WireProblem check(const std::uint8_t* data, std::size_t size, Walk walk) {
  try {
    WireReader reader(data, size);
    reader.skip(kFingerprintBytes, "fingerprint");
    walk(reader);
  } catch (const Malformed& e) {
    return std::string(e.what());
  }
  return std::nullopt;
}

}  // namespace

WireProblem frame_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(4 + 1, "frame_index/role");
    image_data(r, "image.");
  });
}

WireProblem frame_embedding_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(4 + 1, "frame_index/role");
    r.string("encoder_name");
    r.string("encoder");
    const std::int32_t dim = r.count("dim", 4);
    r.elements(dim, 4, "values");
    // decode() reads dim values and ignores what follows: values beyond dim were silently
    // dropped (issue 23, finding 14). The count of values must equal dim.
    if (r.left() % 4 == 0 && r.left() > 0)
      throw Malformed(
          fmt::format("dim: {} declared, but {} values follow; dim must equal the "
                      "count of values",
                      dim, static_cast<std::size_t>(dim) + r.left() / 4));
    if (r.left() > 0)
      throw Malformed(
          fmt::format("dim: {} values declared, but {} byte(s) follow them", dim, r.left()));
  });
}

WireProblem control_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.skip(1, "command");
    r.string("episode");
    r.skip(4, "num_frames");
    r.string("task_id");
    r.skip(1 + 1, "goal_mode/reward_mode");
    const std::int32_t images = r.count("num_subgoal_images", kMinImageData);
    for (std::int32_t k = 0; k < images; ++k) image_data(r, fmt::format("subgoal_images[{}].", k));
  });
}

WireProblem bot_core_image_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8 + 4 * 4, "utime/width/height/row_stride/pixelformat");
    r.bytes("size");
    const std::int32_t entries = r.count("nmetadata", kMinImageMetadata);
    for (std::int32_t k = 0; k < entries; ++k) {
      r.string(fmt::format("metadata[{}].key", k));
      r.bytes(fmt::format("metadata[{}].n", k));
    }
  });
}

WireProblem task_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "created_utime");
    r.string("id");
    r.string("encoder");
    r.skip(4 + 8 + 4 + 1, "min_interval/gamma/window/normalize");
    // Each frame has an embedding row, a frame index and a label.
    const std::int32_t frames = r.count("num_frames", 4 + 4);
    const std::int32_t dim = r.dimension("dim");
    for (std::int32_t t = 0; t < frames; ++t) r.elements(dim, 4, "embeddings");
    r.elements(frames, 4 + 4, "frame_indices/labels");
    // Each subgoal has a frame, a budget and a thumbnail.
    const std::int32_t subgoals = r.count("num_subgoals", 4 + 4 + kMinImageData);
    r.elements(subgoals, 4 + 4, "subgoals/budgets");
    for (std::int32_t k = 0; k < subgoals; ++k) image_data(r, fmt::format("thumbnails[{}].", k));
    r.elements(r.count("num_missing", 4), 4, "missing_frames");
  });
}

WireProblem status_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8 + 8, "utime/uptime_s");
    r.string("daemon_id");
    r.skip(4 + 4, "shard_index/shard_count");
    r.string("stream_patterns");
    r.skip(1, "answers_library");
    r.string("encoder");
    r.skip(4 + 4 + 4 + 8, "dim/workers/num_tasks/errors");
    const std::int32_t streams = r.count("num_streams", kMinStreamStatus);
    for (std::int32_t k = 0; k < streams; ++k) {
      const std::string prefix = fmt::format("streams[{}].", k);
      r.string(prefix + "stream");
      r.skip(1, prefix + "role");
      r.string(prefix + "episode");
      r.string(prefix + "task_id");
      r.skip(kMinStreamStatus - 3 * 5 - 1, prefix + "counters");
    }
    r.skip(8 + 8, "streams_evicted/errors_suppressed");
  });
}

WireProblem subgoals_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(1 + 1, "is_final/stored");
    r.string("encoder");
    r.skip(4, "num_frames");
    const std::int32_t dim = r.dimension("dim");
    r.skip(4 + 8 + 4 + 1, "min_interval/gamma/window/normalize");
    r.skip(4 * 4, "page/num_pages/total_subgoals/total_missing");
    const std::int32_t subgoals = r.count("num_subgoals", kMinSubgoal);
    r.elements(subgoals, 3 * 4, "subgoals/subgoal_frames/budgets");
    for (std::int32_t k = 0; k < subgoals; ++k) r.elements(dim, 4, "embeddings");
    for (std::int32_t k = 0; k < subgoals; ++k) image_data(r, fmt::format("thumbnails[{}].", k));
    r.elements(r.count("num_missing", 4), 4, "missing_frames");
    r.skip(4 + 8, "num_dropped/decompose_ms");
  });
}

WireProblem task_list_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8 + 4 * 3, "utime/page/num_pages/total_tasks");
    const std::int32_t tasks = r.count("num_tasks", kMinTaskInfo);
    for (std::int32_t k = 0; k < tasks; ++k) {
      const std::string prefix = fmt::format("tasks[{}].", k);
      r.string(prefix + "id");
      r.string(prefix + "encoder");
      r.skip(4 + 4 + 8, prefix + "dim/num_frames/created_utime");
      r.elements(r.count(prefix + "num_subgoals", 4 + 4), 4 + 4, prefix + "subgoals/budgets");
    }
  });
}

WireProblem embedding_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8 + 8, "utime/frame_utime");
    r.string("stream");
    r.string("episode");
    r.skip(4, "frame_index");
    r.string("encoder");
    r.elements(r.count("dim", 4), 4, "values");
  });
}

WireProblem goal_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8 + 8, "utime/frame_utime");
    r.string("stream");
    r.string("episode");
    r.skip(4, "frame_index");
    r.string("task_id");
    r.skip(1 + 1 + 6 * 4 + 2 * 8 + 3 + 4, "goal_mode .. nearest_frame");
    r.skip(6 * 8, "reward");
    r.skip(8, "latency_us");
  });
}

WireProblem error_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(4, "frame_index");
    r.string("channel");
    r.string("code");
    r.string("text");
  });
}

WireProblem following_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8 + 8, "utime/request_utime");
    r.string("stream");
    r.string("task_id");
    r.skip(1 + 1 + 4, "goal_mode/reward_mode/num_goals");
  });
}

WireProblem sim_observation_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(4, "step");
    image_data(r, "image.");
    r.elements(r.count("num_proprio", 4), 4, "proprio");
  });
}

WireProblem sim_state_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(4 + 8, "step/seed");
    r.string("task_order");
    r.elements(r.count("nq", 8), 8, "qpos");
    r.skip(1, "grasped");
    r.bytes("num_subtasks");  // one boolean (a byte) each
  });
}

WireProblem sim_action_wire_problem(const std::uint8_t* data, std::size_t size) {
  return check(data, size, [](WireReader& r) {
    r.skip(8, "utime");
    r.string("stream");
    r.string("episode");
    r.skip(4 + 4 * 4 + 4, "step/dx/dy/dz/gripper/goal_index");
  });
}

}  // namespace uvd::proto
