/// @file Client: control messages, frames, and the inbox behind the wait_* helpers.

#include "clients/lib/uvd_client.h"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <tuple>

#include "daemon/bus/bus.h"
#include "proto_lcm/error_code.h"
#include "proto_lcm/image_codec.h"
#include "proto_lcm/lcm_url.h"
#include "proto_lcm/paging.h"

namespace uvd::client {
namespace {

// How many unclaimed goals and errors the inbox keeps for the wait_* helpers.
constexpr std::size_t kInboxLimit = 1024;
// Daemon error codes that end a demo before its subgoals exist.
const std::set<proto::ErrorCode> kDemoFatalCodes = {
    proto::ErrorCode::kBadTaskId,     proto::ErrorCode::kTaskExists,
    proto::ErrorCode::kDemoActive,    proto::ErrorCode::kNoDemo,
    proto::ErrorCode::kEmptyDemo,     proto::ErrorCode::kBadEmbedding,
    proto::ErrorCode::kDemoAbandoned, proto::ErrorCode::kBadStream,
    proto::ErrorCode::kTooManyStreams};

// Daemon error codes that answer GET_TASK instead of its subgoals.
// too_large: the task's pages would exceed uvdd's max-output-bytes; asking again cannot help.
const std::set<proto::ErrorCode> kGetTaskFatalCodes = {
    proto::ErrorCode::kUnknownTask, proto::ErrorCode::kBadTaskId, proto::ErrorCode::kTooLarge};

bool has_code(const uvd::error_t& e, const std::set<proto::ErrorCode>& codes) {
  const auto code = proto::error_code_from_wire(e.code);
  return code && codes.count(*code) != 0;
}

bool ends_demo(const uvd::error_t& e) { return has_code(e, kDemoFatalCodes); }

template <typename T>
void push_bounded(std::deque<T>& queue, const T& item) {
  queue.push_back(item);
  if (queue.size() > kInboxLimit) queue.pop_front();
}

std::string describe(const uvd::error_t& e) {
  return "uvdd rejected it: " + e.code + ": " + e.text;
}

}  // namespace

// A goal of a stream this client follows, but of another task than the followed one.
struct ForeignGoal {
  uvd::goal_t goal;
  std::optional<std::string> followed;  // the task this client follows (none after a refusal)
};

struct Client::Inbox {
  std::function<void(const uvd::goal_t&)> goal_cb;
  std::function<void(const uvd::subgoals_t&)> subgoals_cb;
  std::function<void(const uvd::error_t&)> error_cb;
  std::function<void(const uvd::status_t&)> status_cb;
  std::function<void(const uvd::task_list_t&)> tasks_cb;
  std::function<void(const uvd::embedding_t&)> embedding_cb;

  proto::SubgoalPages subgoal_pages;
  proto::TaskListPages task_pages;
  std::deque<uvd::goal_t> goals;
  std::deque<ForeignGoal> foreign_goals;
  std::deque<uvd::following_t> acks;
  // Streams this client made follow a task: the task confirmed (nullopt: refused, none).
  std::map<std::string, std::optional<std::string>> followed;
  std::deque<uvd::error_t> errors;
  std::map<std::pair<std::string, std::string>, uvd::subgoals_t> finals;
  std::optional<uvd::task_list_t> tasks;
  std::optional<uvd::status_t> status;

  void goal(const uvd::goal_t& m, const bus::Received&) {
    const auto it = followed.find(m.stream);
    if (it != followed.end() && it->second != m.task_id) {
      push_bounded(foreign_goals, ForeignGoal{m, it->second});
      return;
    }
    push_bounded(goals, m);
    if (goal_cb) goal_cb(m);
  }
  void following(const uvd::following_t& m, const bus::Received&) { push_bounded(acks, m); }
  void subgoals(const uvd::subgoals_t& page, const bus::Received&) {
    const std::optional<uvd::subgoals_t> m = subgoal_pages.add(page);
    if (!m) return;
    if (m->is_final) finals[{m->stream, m->episode}] = *m;
    if (subgoals_cb) subgoals_cb(*m);
  }
  void error(const uvd::error_t& m, const bus::Received&) {
    push_bounded(errors, m);
    if (error_cb) error_cb(m);
  }
  void status_msg(const uvd::status_t& m, const bus::Received&) {
    status = m;
    if (status_cb) status_cb(m);
  }
  void task_list(const uvd::task_list_t& page, const bus::Received&) {
    std::optional<uvd::task_list_t> m = task_pages.add(page);
    if (!m) return;
    tasks = std::move(m);
    if (tasks_cb) tasks_cb(*tasks);
  }
  void embedding(const uvd::embedding_t& m, const bus::Received&) {
    if (embedding_cb) embedding_cb(m);
  }

  // Removes and returns the first error matching `match`.
  template <typename Match>
  std::optional<uvd::error_t> take_error(Match match) {
    for (auto it = errors.begin(); it != errors.end(); ++it) {
      if (match(*it)) {
        uvd::error_t e = *it;
        errors.erase(it);
        return e;
      }
    }
    return std::nullopt;
  }
};

Client::Client(const ClientOptions& options)
    : owned_bus_(bus::make_lcm_bus(options.lcm_url)),
      bus_(*owned_bus_),
      channels_(options.prefix),
      inbox_(std::make_unique<Inbox>()) {
  subscribe_outputs();
}

Client::Client(bus::Bus& bus, const std::string& prefix)
    : bus_(bus), channels_(prefix), inbox_(std::make_unique<Inbox>()) {
  subscribe_outputs();
}

Client::~Client() = default;

void Client::subscribe_outputs() {
  Inbox* in = inbox_.get();
  subscriptions_.push_back(bus_.subscribe(channels_.goal, &Inbox::goal, in, 1000));
  // Long lists arrive as bursts of pages.
  subscriptions_.push_back(bus_.subscribe(channels_.subgoals, &Inbox::subgoals, in, 2000));
  subscriptions_.push_back(bus_.subscribe(channels_.error, &Inbox::error, in, 1000));
  subscriptions_.push_back(bus_.subscribe(channels_.status, &Inbox::status_msg, in, 10));
  subscriptions_.push_back(bus_.subscribe(channels_.tasks, &Inbox::task_list, in, 200));
  subscriptions_.push_back(bus_.subscribe(channels_.following, &Inbox::following, in, 100));
}

std::int64_t Client::send_control(uvd::control_t control) {
  control.utime = bus::now_utime();
  control.num_subgoal_images = static_cast<int>(control.subgoal_images.size());
  bus_.publish(channels_.control, control);
  return control.utime;
}

void Client::begin_demo(const std::string& stream, const std::string& episode) {
  uvd::control_t c{};
  c.stream = stream;
  c.command = uvd::control_t::COMMAND_BEGIN_DEMO;
  c.episode = episode;
  c.num_frames = -1;
  send_control(std::move(c));
}

void Client::end_demo(const std::string& stream, const std::string& episode, int num_frames) {
  uvd::control_t c{};
  c.stream = stream;
  c.command = uvd::control_t::COMMAND_END_DEMO;
  c.episode = episode;
  c.num_frames = num_frames;
  send_control(std::move(c));
}

std::int64_t Client::send_frame(const std::string& stream, const std::string& episode,
                                int frame_index, Role role, const cv::Mat& rgb, Encoding encoding,
                                std::int64_t utime) {
  uvd::frame_t frame{};
  frame.utime = utime != 0 ? utime : bus::now_utime();
  frame.stream = stream;
  frame.episode = episode;
  frame.frame_index = frame_index;
  frame.role = static_cast<std::int8_t>(role);
  frame.image = proto::encode(rgb, static_cast<std::int8_t>(encoding));
  send_frame(frame);
  return frame.utime;
}

void Client::send_frame(const uvd::frame_t& frame) {
  if (frame.image.size != static_cast<int>(frame.image.data.size()))
    throw std::invalid_argument("frame.image.size: differs from the number of data bytes");
  const auto bytes = static_cast<std::size_t>(frame.getEncodedSize());
  if (bytes > proto::kMaxMessageBytes)
    throw std::invalid_argument("frame.image: the message would be " + std::to_string(bytes) +
                                " bytes, over the " + std::to_string(proto::kMaxMessageBytes) +
                                " that reach every receiver; send a smaller image or a "
                                "compressed encoding");
  bus_.publish(channels_.frame, frame);
}

std::int64_t Client::send_embedding(const std::string& stream, const std::string& episode,
                                    int frame_index, Role role, const std::string& encoder,
                                    const std::vector<float>& values,
                                    const std::string& encoder_name, std::int64_t utime) {
  uvd::frame_embedding_t m{};
  m.utime = utime != 0 ? utime : bus::now_utime();
  m.stream = stream;
  m.episode = episode;
  m.frame_index = frame_index;
  m.role = static_cast<std::int8_t>(role);
  m.encoder_name = encoder_name;
  m.encoder = encoder;
  m.dim = static_cast<int>(values.size());
  m.values = values;
  bus_.publish(channels_.frame_embedding, m);
  return m.utime;
}

uvd::following_t Client::follow_task(const std::string& stream, const std::string& task_id,
                                     GoalMode goal_mode, RewardMode reward_mode,
                                     std::chrono::milliseconds timeout,
                                     std::chrono::milliseconds resend_every) {
  uvd::control_t c{};
  c.stream = stream;
  c.command = uvd::control_t::COMMAND_SET_TASK;
  c.num_frames = -1;
  c.task_id = task_id;
  c.goal_mode = static_cast<std::int8_t>(goal_mode);
  c.reward_mode = static_cast<std::int8_t>(reward_mode);
  return set_task(c, timeout, resend_every);
}

uvd::following_t Client::follow_images(const std::string& stream,
                                       const std::vector<cv::Mat>& rgb_subgoals,
                                       RewardMode reward_mode, std::chrono::milliseconds timeout,
                                       std::chrono::milliseconds resend_every) {
  uvd::control_t c{};
  c.stream = stream;
  c.command = uvd::control_t::COMMAND_SET_TASK;
  c.num_frames = -1;
  c.goal_mode = uvd::control_t::GOAL_MODE_DISTANCE;
  c.reward_mode = static_cast<std::int8_t>(reward_mode);
  for (const cv::Mat& rgb : rgb_subgoals)
    c.subgoal_images.push_back(proto::encode(rgb, uvd::image_data_t::ENCODING_PNG));
  return set_task(c, timeout, resend_every);
}

uvd::following_t Client::set_task(const uvd::control_t& command, std::chrono::milliseconds timeout,
                                  std::chrono::milliseconds resend_every) {
  const std::string& stream = command.stream;
  // uvdd refuses a SET_TASK with an error_t on the control channel for the stream, with no
  // frame and the command's (empty) episode.
  const auto refusal = [&](const uvd::error_t& e) {
    return e.stream == stream && e.frame_index < 0 && e.episode == command.episode &&
           e.channel == channels_.control;
  };
  // What the inbox holds for this stream answers earlier commands.
  while (inbox_->take_error(refusal)) {
  }
  auto& acks = inbox_->acks;
  acks.erase(std::remove_if(acks.begin(), acks.end(),
                            [&](const uvd::following_t& a) { return a.stream == stream; }),
             acks.end());
  std::set<std::int64_t> sent{send_control(command)};
  auto next_send = std::chrono::steady_clock::now() + resend_every;
  std::optional<uvd::following_t> ack;
  std::optional<uvd::error_t> failure;
  pump_until(
      [&] {
        for (auto it = acks.begin(); it != acks.end(); ++it) {
          if (it->stream == stream && sent.count(it->request_utime) != 0) {
            ack = *it;
            acks.erase(it);
            return true;
          }
        }
        failure = inbox_->take_error(refusal);
        if (failure) return true;
        if (std::chrono::steady_clock::now() >= next_send) {
          sent.insert(send_control(command));
          next_send += resend_every;
        }
        return false;
      },
      timeout, "uvdd to confirm SET_TASK of stream " + stream);
  if (failure) {
    inbox_->followed[stream] = std::nullopt;
    throw ClientError(describe(*failure), failure);
  }
  inbox_->followed[stream] = ack->task_id;
  // Goals still queued for this stream belong to what it followed before.
  auto& goals = inbox_->goals;
  goals.erase(std::remove_if(goals.begin(), goals.end(),
                             [&](const uvd::goal_t& g) {
                               return g.stream == stream && g.task_id != ack->task_id;
                             }),
              goals.end());
  return *ack;
}

void Client::reset(const std::string& stream) {
  uvd::control_t c{};
  c.stream = stream;
  c.command = uvd::control_t::COMMAND_RESET;
  c.num_frames = -1;
  send_control(std::move(c));
}

void Client::delete_task(const std::string& task_id) {
  uvd::control_t c{};
  c.command = uvd::control_t::COMMAND_DELETE_TASK;
  c.num_frames = -1;
  c.task_id = task_id;
  send_control(std::move(c));
}

void Client::request_tasks() {
  uvd::control_t c{};
  c.command = uvd::control_t::COMMAND_LIST_TASKS;
  c.num_frames = -1;
  send_control(std::move(c));
}

void Client::request_task_subgoals(const std::string& task_id) {
  uvd::control_t c{};
  c.command = uvd::control_t::COMMAND_GET_TASK;
  c.num_frames = -1;
  c.task_id = task_id;
  send_control(std::move(c));
}

void Client::on_goal(std::function<void(const uvd::goal_t&)> cb) {
  inbox_->goal_cb = std::move(cb);
}
void Client::on_subgoals(std::function<void(const uvd::subgoals_t&)> cb) {
  inbox_->subgoals_cb = std::move(cb);
}
void Client::on_error(std::function<void(const uvd::error_t&)> cb) {
  inbox_->error_cb = std::move(cb);
}
void Client::on_status(std::function<void(const uvd::status_t&)> cb) {
  inbox_->status_cb = std::move(cb);
}
void Client::on_tasks(std::function<void(const uvd::task_list_t&)> cb) {
  inbox_->tasks_cb = std::move(cb);
}
void Client::on_embedding(std::function<void(const uvd::embedding_t&)> cb) {
  inbox_->embedding_cb = std::move(cb);
  if (!embedding_subscribed_) {
    subscriptions_.push_back(
        bus_.subscribe(channels_.embedding, &Inbox::embedding, inbox_.get(), 1000));
    embedding_subscribed_ = true;
  }
}

int Client::handle(int timeout_ms) { return bus_.handle(timeout_ms); }

template <typename Predicate>
void Client::pump_until(Predicate done, std::chrono::milliseconds timeout,
                        const std::string& what) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!done()) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0)
      throw ClientError("timed out after " + std::to_string(timeout.count()) + " ms waiting for " +
                            what + " (is uvdd running on this bus?)",
                        std::nullopt);
    bus_.handle(static_cast<int>(std::min<std::int64_t>(left.count(), 100)));
  }
}

template <typename Predicate>
void Client::pump_resending(Predicate done, const std::function<void()>& send,
                            std::chrono::milliseconds timeout,
                            std::chrono::milliseconds resend_every, const std::string& what) {
  send();
  auto next_send = std::chrono::steady_clock::now() + resend_every;
  pump_until(
      [&] {
        if (done()) return true;
        if (std::chrono::steady_clock::now() >= next_send) {
          send();
          next_send += resend_every;
        }
        return false;
      },
      timeout, what);
}

uvd::goal_t Client::wait_goal(const std::string& stream, const std::string& episode,
                              int frame_index, std::chrono::milliseconds timeout) {
  std::optional<uvd::goal_t> found;
  std::optional<ForeignGoal> foreign;
  std::optional<uvd::error_t> failure;
  const auto is_frame = [&](const uvd::goal_t& g) {
    return g.stream == stream && g.episode == episode && g.frame_index == frame_index;
  };
  pump_until(
      [&] {
        auto& goals = inbox_->goals;
        for (auto it = goals.begin(); it != goals.end(); ++it) {
          if (is_frame(*it)) {
            found = *it;
            goals.erase(it);
            return true;
          }
        }
        auto& others = inbox_->foreign_goals;
        for (auto it = others.begin(); it != others.end(); ++it) {
          if (is_frame(it->goal)) {
            foreign = *it;
            others.erase(it);
            return true;
          }
        }
        failure = inbox_->take_error([&](const uvd::error_t& e) {
          return e.stream == stream && e.episode == episode && e.frame_index == frame_index;
        });
        return failure.has_value();
      },
      timeout, "the goal of frame " + std::to_string(frame_index) + " of stream " + stream);
  if (failure) throw ClientError(describe(*failure), failure);
  if (foreign) {
    throw ClientError("frame " + std::to_string(frame_index) + " of stream " + stream +
                          " was answered for task '" + foreign->goal.task_id + "', but " +
                          (foreign->followed ? "this client follows task '" + *foreign->followed +
                                                   "' on it (did another process send SET_TASK?)"
                                             : std::string("its SET_TASK was refused: it "
                                                           "follows no task")),
                      std::nullopt);
  }
  return *found;
}

uvd::subgoals_t Client::wait_final_subgoals(const std::string& stream, const std::string& episode,
                                            std::chrono::milliseconds timeout) {
  return await_final_subgoals(stream, episode, timeout, [] {});
}

uvd::subgoals_t Client::finish_demo(const std::string& stream, const std::string& episode,
                                    int num_frames, std::chrono::milliseconds timeout,
                                    std::chrono::milliseconds resend_every) {
  const auto refusal = [&](const uvd::error_t& e) {
    return e.stream == stream && e.episode == episode && e.frame_index < 0 &&
           e.code == proto::wire_name(proto::ErrorCode::kDemoIncomplete);
  };
  // uvdd answers this demo only once END_DEMO came: what the inbox holds is stale.
  inbox_->finals.erase({stream, episode});
  while (inbox_->take_error(refusal)) {
  }
  end_demo(stream, episode, num_frames);
  int repeats = 0;
  auto next_send = std::chrono::steady_clock::now() + resend_every;
  try {
    return await_final_subgoals(stream, episode, timeout, [&] {
      if (std::chrono::steady_clock::now() < next_send) return;
      end_demo(stream, episode, num_frames);
      ++repeats;
      next_send += resend_every;
    });
  } catch (const ClientError& e) {
    const bool closed_before =
        repeats > 0 && e.error && e.error->code == proto::wire_name(proto::ErrorCode::kNoDemo);
    if (!closed_before) throw;
    // An earlier END_DEMO closed the demo, and its answer was lost.
    if (auto refused = inbox_->take_error(refusal)) throw ClientError(describe(*refused), refused);
    throw ClientError(std::string(e.what()) +
                          " (an earlier END_DEMO may have closed it: a refused demo is not kept)",
                      e.error);
  }
}

uvd::subgoals_t Client::await_final_subgoals(const std::string& stream, const std::string& episode,
                                             std::chrono::milliseconds timeout,
                                             const std::function<void()>& on_tick) {
  std::optional<uvd::error_t> failure;
  const std::pair<std::string, std::string> key{stream, episode};
  pump_until(
      [&] {
        if (inbox_->finals.count(key) != 0) return true;
        failure = inbox_->take_error([&](const uvd::error_t& e) {
          return e.stream == stream && e.episode == episode && e.frame_index < 0 && ends_demo(e);
        });
        if (failure) return true;
        on_tick();
        return false;
      },
      timeout, "the subgoals of demo " + episode);
  if (failure) throw ClientError(describe(*failure), failure);
  uvd::subgoals_t out = inbox_->finals[key];
  inbox_->finals.erase(key);
  return out;
}

uvd::subgoals_t Client::fetch_task_subgoals(const std::string& task_id,
                                            std::chrono::milliseconds timeout,
                                            std::chrono::milliseconds resend_every) {
  // The answer echoes the request's empty stream; demo lists always have one.
  const std::pair<std::string, std::string> key{"", task_id};
  const auto refuses_it = [&](const uvd::error_t& e) {
    return e.channel == channels_.control && e.episode == task_id && e.frame_index < 0 &&
           has_code(e, kGetTaskFatalCodes);
  };
  // What the inbox kept from earlier requests (maybe another client's) may be stale: the task
  // may have been recorded, deleted or recorded again since.
  inbox_->finals.erase(key);
  while (inbox_->take_error(refuses_it)) {
  }
  std::optional<uvd::error_t> failure;
  pump_resending(
      [&] {
        if (inbox_->finals.count(key) != 0) return true;
        failure = inbox_->take_error(refuses_it);
        return failure.has_value();
      },
      [&] { request_task_subgoals(task_id); }, timeout, resend_every,
      "the subgoals of task " + task_id);
  if (failure) throw ClientError(describe(*failure), failure);
  uvd::subgoals_t out = inbox_->finals[key];
  inbox_->finals.erase(key);
  return out;
}

uvd::task_list_t Client::wait_tasks(std::chrono::milliseconds timeout) {
  inbox_->tasks.reset();
  pump_until([&] { return inbox_->tasks.has_value(); }, timeout, "the task list");
  return *inbox_->tasks;
}

uvd::task_list_t Client::fetch_tasks(std::chrono::milliseconds timeout,
                                     std::chrono::milliseconds resend_every) {
  inbox_->tasks.reset();
  pump_resending([&] { return inbox_->tasks.has_value(); }, [&] { request_tasks(); }, timeout,
                 resend_every, "the task list");
  return *inbox_->tasks;
}

uvd::status_t Client::wait_status(std::chrono::milliseconds timeout) {
  inbox_->status.reset();
  pump_until([&] { return inbox_->status.has_value(); }, timeout, "a status heartbeat");
  return *inbox_->status;
}

}  // namespace uvd::client
