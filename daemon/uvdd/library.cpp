/// @file Library.

#include "daemon/uvdd/library.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <optional>
#include <utility>

#include "daemon/uvdd/subgoal_list.h"
#include "proto_lcm/paging.h"

namespace uvd::uvdd {
namespace {

using bus::steady_ns;

// Requesters remembered at once; beyond it those whose bucket is full again are forgotten.
constexpr std::size_t kMaxRequesters = 1024;
constexpr double kRequestBurstS = 2.0;
// How often the data directory is checked for other daemons' changes.
constexpr auto kRefreshPeriod = std::chrono::seconds(1);

}  // namespace

Library::Library(TaskStore& tasks, Outputs& outputs, LibraryLimits limits, bool announces)
    : tasks_(tasks),
      outputs_(outputs),
      limits_(limits),
      announces_(announces),
      total_(TokenBucket::full(limits.total_rate * kRequestBurstS, steady_ns())),
      output_(TokenBucket::full(limits.output_rate, steady_ns())),
      thread_([this] { run(); }) {}

Library::~Library() { stop(); }

void Library::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
    pending_.clear();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

const char* Library::name(std::int8_t command) {
  switch (command) {
    case uvd::control_t::COMMAND_LIST_TASKS:
      return "LIST_TASKS";
    case uvd::control_t::COMMAND_GET_TASK:
      return "GET_TASK";
    default:
      return "DELETE_TASK";
  }
}

bool Library::admit(const uvd::control_t& control, const std::string& channel,
                    std::int64_t now_ns) {
  const ErrorContext where{control.stream, control.task_id, -1, channel};
  const double burst = limits_.request_rate * kRequestBurstS;
  if (per_requester_.size() >= kMaxRequesters && per_requester_.count(control.stream) == 0) {
    for (auto it = per_requester_.begin(); it != per_requester_.end();) {
      it->second.refill(limits_.request_rate, burst, now_ns);
      it = it->second.tokens >= burst ? per_requester_.erase(it) : std::next(it);
    }
    if (per_requester_.size() >= kMaxRequesters) per_requester_.clear();
  }
  auto it = per_requester_.find(control.stream);
  if (it == per_requester_.end())
    it = per_requester_.emplace(control.stream, TokenBucket::full(burst, now_ns)).first;
  if (!it->second.take(limits_.request_rate, burst, now_ns)) {
    outputs_.error(where, ErrorCode::kRateLimited,
                   fmt::format("{}: more than library-request-rate = {} requests per second from "
                               "requester '{}' (the request's stream); this one was dropped",
                               name(control.command), limits_.request_rate, control.stream));
    return false;
  }
  if (!total_.take(limits_.total_rate, limits_.total_rate * kRequestBurstS, now_ns)) {
    outputs_.error(where, ErrorCode::kRateLimited,
                   fmt::format("{}: more than library-total-rate = {} requests per second from "
                               "all requesters; this one was dropped",
                               name(control.command), limits_.total_rate));
    return false;
  }
  return true;
}

bool Library::admit_delete(const uvd::control_t& control, const bus::Received& where) {
  return admit(control, where.channel, steady_ns());
}

void Library::request(const uvd::control_t& control, const bus::Received& where) {
  const auto same = [&](const Request& r) {
    return r.control.command == control.command && r.control.stream == control.stream &&
           r.control.task_id == control.task_id;
  };
  // A repeat counts against the requester's rate before it is merged with the one pending, so a
  // flood of the same request is told rate_limited whether or not its answer is still on the way.
  if (!admit(control, where.channel, steady_ns())) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (std::any_of(pending_.begin(), pending_.end(), same)) return;  // answered by that one
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopping_) return;
    if (pending_.size() >= limits_.max_pending) {
      outputs_.error({control.stream, control.task_id, -1, where.channel}, ErrorCode::kRateLimited,
                     fmt::format("{}: {} library requests wait for their answers (answers go out "
                                 "at library-output-rate = {} bytes per second); this one was "
                                 "dropped",
                                 name(control.command), pending_.size(), limits_.output_rate));
      return;
    }
    pending_.push_back(Request{control, where.channel});
  }
  wake_.notify_one();
}

void Library::announce() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    announce_asked_ = true;
  }
  wake_.notify_one();
}

void Library::refresh_and_announce(bool asked) {
  const bool changed = tasks_.refresh();
  if (announces_ && (changed || asked)) outputs_.tasks(task_list(tasks_));
}

void Library::run() {
  auto next_refresh = std::chrono::steady_clock::now() + kRefreshPeriod;
  for (;;) {
    std::optional<Request> request;
    bool asked = false;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait_until(lock, next_refresh,
                       [this] { return stopping_ || announce_asked_ || !pending_.empty(); });
      if (stopping_) return;
      asked = std::exchange(announce_asked_, false);
      if (!pending_.empty()) {
        request = std::move(pending_.front());
        pending_.pop_front();
      }
    }
    try {
      if (asked || std::chrono::steady_clock::now() >= next_refresh) {
        next_refresh = std::chrono::steady_clock::now() + kRefreshPeriod;
        refresh_and_announce(asked);
      }
      if (request) answer(*request);
    } catch (const std::exception& e) {
      if (request)
        outputs_.error({request->control.stream, request->control.task_id, -1, request->channel},
                       ErrorCode::kInternalError, e.what());
      else
        spdlog::error("tasks: refreshing the library failed: {}", e.what());
    }
  }
}

template <typename Page, typename Publish>
bool Library::publish_paced(const std::vector<Page>& pages, const Publish& publish) {
  for (const Page& page : pages) {
    const auto bytes = static_cast<double>(page.getEncodedSize());
    for (;;) {
      const std::int64_t now = steady_ns();
      output_.refill(limits_.output_rate, std::max(limits_.output_rate, bytes), now);
      if (output_.tokens >= bytes) break;
      const auto wait =
          std::chrono::duration<double>((bytes - output_.tokens) / limits_.output_rate);
      std::unique_lock<std::mutex> lock(mutex_);
      if (wake_.wait_for(lock, wait, [this] { return stopping_; })) return false;
    }
    output_.tokens -= bytes;
    publish(page);
  }
  return true;
}

void Library::answer(const Request& request) {
  const uvd::control_t& c = request.control;
  if (c.command == uvd::control_t::COMMAND_LIST_TASKS) {
    publish_paced(proto::split_pages(task_list(tasks_), limits_.max_page_bytes),
                  [this](const uvd::task_list_t& page) { outputs_.tasks_page(page); });
    return;
  }
  // Errors name the task in the episode field: the task id is the demo's episode id.
  const ErrorContext where{c.stream, c.task_id, -1, request.channel};
  // A task this daemon does not know may be one another daemon sharing the data directory just
  // stored: get() reads its file, off the bus thread.
  const std::shared_ptr<const StoredTask> task = tasks_.get(c.task_id);
  if (!task) {
    outputs_.error(where, ErrorCode::kUnknownTask,
                   fmt::format("task_id: no task '{}' in the library", c.task_id));
    return;
  }
  const std::vector<uvd::subgoals_t> pages =
      proto::split_pages(stored_task_subgoals(*task, c.stream), limits_.max_page_bytes);
  for (const uvd::subgoals_t& page : pages) {
    const auto bytes = static_cast<std::size_t>(page.getEncodedSize());
    if (bytes <= limits_.max_page_bytes) continue;
    outputs_.error(where, ErrorCode::kTooLarge,
                   fmt::format("task_id: a page of task '{}' with one subgoal ({}-d embedding and "
                               "thumbnail) takes {} bytes, over max-output-bytes = {}; raise "
                               "max-output-bytes (up to {}) or read the task file with uvd tasks "
                               "export {}",
                               c.task_id, task->record.dim, bytes, limits_.max_page_bytes,
                               proto::kMaxMessageBytes, c.task_id));
    return;
  }
  publish_paced(pages, [this](const uvd::subgoals_t& page) { outputs_.subgoals_page(page); });
}

}  // namespace uvd::uvdd
