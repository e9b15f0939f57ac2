#pragma once
/// @file The task library's requests (LIST_TASKS, GET_TASK): admitted on the bus thread within
/// rate limits, answered on a thread of their own within a byte rate, so that a flood of
/// 45-byte requests for megabytes of answers never stalls the streams. The same thread takes in
/// what other daemons sharing the data directory changed (TaskStore::refresh(), every second)
/// and announces the task list: task files are never read on the bus thread.

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <string>
#include <thread>

#include "daemon/bus/bus.h"
#include "daemon/uvdd/outputs.h"
#include "daemon/uvdd/task_store.h"
#include "daemon/uvdd/token_bucket.h"
#include "uvd/control_t.hpp"

namespace uvd::uvdd {

/// How much the library answers.
struct LibraryLimits {
  double request_rate = 5;         ///< Requests per second per requester (2 s burst).
  double total_rate = 20;          ///< Requests per second of all requesters (2 s burst).
  double output_rate = 8e6;        ///< Bytes per second of answers (1 s burst).
  std::size_t max_page_bytes = 0;  ///< Largest page (--max-output-bytes).
  std::size_t max_pending = 8;     ///< Requests waiting for the answering thread.
};

/// Answers LIST_TASKS and GET_TASK. A requester is the request's stream field (LCM names no
/// sender; empty is one requester too). A request over its requester's rate, the total rate or
/// the pending bound is refused with rate_limited; one that repeats a pending request (same
/// command, stream and task) is dropped silently, as the pending answer, published to everyone,
/// answers both. Answers are published page by page, no faster than output_rate; a GET_TASK
/// answer whose single subgoal does not fit in max_page_bytes is refused with too_large.
class Library {
 public:
  /// `announces`: this daemon publishes the task list when the library changes (the one
  /// daemon of a fleet answering library commands); every daemon refreshes its store.
  Library(TaskStore& tasks, Outputs& outputs, LibraryLimits limits, bool announces);
  /// Stops the answering thread (pending requests are dropped).
  ~Library();
  Library(const Library&) = delete;
  Library& operator=(const Library&) = delete;

  /// Takes a LIST_TASKS or GET_TASK in, or refuses it. Bus thread.
  void request(const uvd::control_t& control, const bus::Received& where);
  /// True if a DELETE_TASK (answered on the bus thread) from this requester is within the rates;
  /// else publishes rate_limited. Bus thread.
  bool admit_delete(const uvd::control_t& control, const bus::Received& where);
  /// Publishes the task list soon, off the bus thread (if `announces`). Any thread.
  void announce();
  /// Stops the answering thread after the answer in progress (idempotent).
  void stop();

 private:
  struct Request {
    uvd::control_t control;
    std::string channel;
  };
  // The rates admit one more request of this requester at `now_ns`; else publishes why not.
  bool admit(const uvd::control_t& control, const std::string& channel, std::int64_t now_ns);
  void run();
  void answer(const Request& request);
  // Takes in the data directory's changes; announces the list if it changed or was asked to.
  void refresh_and_announce(bool asked);
  // Publishes `pages` one by one within the byte rate; false if stopped meanwhile.
  template <typename Page, typename Publish>
  bool publish_paced(const std::vector<Page>& pages, const Publish& publish);
  static const char* name(std::int8_t command);

  TaskStore& tasks_;
  Outputs& outputs_;
  LibraryLimits limits_;
  bool announces_;
  // Bus thread only.
  std::map<std::string, TokenBucket> per_requester_;
  TokenBucket total_;
  // Shared with the answering thread.
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Request> pending_;
  bool stopping_ = false;
  bool announce_asked_ = false;
  TokenBucket output_;  // answering thread only
  std::thread thread_;  // last: started once the rest is ready
};

}  // namespace uvd::uvdd
