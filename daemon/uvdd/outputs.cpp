/// @file Outputs.

#include "daemon/uvdd/outputs.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <chrono>

#include "proto_lcm/ids.h"
#include "proto_lcm/paging.h"
#include "uvd/error_t.hpp"

namespace uvd::uvdd {
namespace {

// Longest stream or episode echoed in an error_t.
constexpr std::size_t kMaxEchoedId = 256;

// An id of the refused input as it is echoed: itself when it is short printable text (so the
// sender recognises its error, e.g. a stream id with a space), else empty: a 3 MB or
// control-character id is never copied into an error, a heartbeat or a log line (the error's
// text says what was wrong with it).
std::string echoed(const std::string& id) {
  return proto::printable_text_problem(id, kMaxEchoedId) ? std::string() : id;
}

}  // namespace

Outputs::Outputs(bus::Bus& bus, proto::Channels channels, OutputLimits limits)
    : bus_(bus),
      channels_(std::move(channels)),
      max_page_bytes_(limits.max_page_bytes),
      limiter_(limits.errors, std::move(limits.errors_per_code), limits.errors_total) {}

template <typename Message>
void Outputs::send(const std::string& channel, const Message& message) {
  try {
    bus_.publish(channel, message);
  } catch (const std::exception& e) {
    spdlog::error("publish on {} failed: {}", channel, e.what());
  }
}

void Outputs::error(const ErrorContext& where, ErrorCode code, const std::string& text) {
  const std::optional<std::int64_t> suppressed =
      limiter_.admit(where.stream, code, bus::steady_ns());
  if (!suppressed) return;
  uvd::error_t message{};
  message.utime = bus::now_utime();
  message.stream = echoed(where.stream);
  message.episode = echoed(where.episode);
  message.frame_index = where.frame_index;
  message.channel = where.channel;
  message.code = std::string(proto::wire_name(code));
  message.text = *suppressed == 0
                     ? text
                     : fmt::format(
                           "{} ({} more {} error(s) of this stream suppressed since the "
                           "previous one)",
                           text, *suppressed, message.code);
  ++errors_;
  spdlog::warn("rejected: stream '{}' episode '{}' frame {}: {}: {}", message.stream,
               message.episode, where.frame_index, message.code, message.text);
  send(channels_.error, message);
}

void Outputs::embedding(const uvd::embedding_t& message) { send(channels_.embedding, message); }
void Outputs::subgoals(const uvd::subgoals_t& message) {
  for (const uvd::subgoals_t& page : proto::split_pages(message, max_page_bytes_))
    send(channels_.subgoals, page);
}
void Outputs::subgoals_page(const uvd::subgoals_t& page) { send(channels_.subgoals, page); }
void Outputs::goal(const uvd::goal_t& message) { send(channels_.goal, message); }

void Outputs::following(const uvd::following_t& message) { send(channels_.following, message); }
void Outputs::status(const uvd::status_t& message) { send(channels_.status, message); }
void Outputs::tasks(const uvd::task_list_t& message) {
  for (const uvd::task_list_t& page : proto::split_pages(message, max_page_bytes_))
    send(channels_.tasks, page);
}
void Outputs::tasks_page(const uvd::task_list_t& page) { send(channels_.tasks, page); }

}  // namespace uvd::uvdd
