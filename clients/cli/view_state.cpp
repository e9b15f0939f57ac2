/// @file The state behind `uvd view`: latest per stream, bounded history.

#include "clients/cli/view_state.h"

#include <algorithm>
#include <set>
#include <utility>

#include "daemon/bus/bus.h"
#include "proto_lcm/modes.h"

namespace uvd::cli {
namespace {

const char* encoding_name(std::int8_t encoding) {
  switch (encoding) {
    case uvd::image_data_t::ENCODING_JPEG:
      return "jpeg";
    case uvd::image_data_t::ENCODING_PNG:
      return "png";
    case uvd::image_data_t::ENCODING_RGB8:
      return "rgb8";
    case uvd::image_data_t::ENCODING_BGR8:
      return "bgr8";
    case uvd::image_data_t::ENCODING_MONO8:
      return "mono8";
    default:
      return "unknown";
  }
}

double seconds_between(ViewState::Clock::time_point from, ViewState::Clock::time_point to) {
  return std::chrono::duration<double>(to - from).count();
}

// Forgets the entry of `map` heard from least recently while it has more than `cap`.
template <typename Map>
std::int64_t forget_stalest(Map& map, int cap) {
  std::int64_t forgotten = 0;
  while (map.size() > static_cast<std::size_t>(std::max(cap, 1))) {
    auto stalest = std::min_element(map.begin(), map.end(), [](const auto& a, const auto& b) {
      return a.second.heard < b.second.heard;
    });
    map.erase(stalest);
    ++forgotten;
  }
  return forgotten;
}

nlohmann::json goal_json(const uvd::goal_t& g) {
  return {{"episode", g.episode},
          {"frame_index", g.frame_index},
          {"task_id", g.task_id},
          {"goal_index", g.goal_index},
          {"next_goal_index", g.next_goal_index},
          {"num_goals", g.num_goals},
          {"goal_frame", g.goal_frame},
          {"next_goal_frame", g.next_goal_frame},
          {"steps_on_goal", g.steps_on_goal},
          {"distance", g.distance},
          {"normalized_distance", g.normalized_distance},
          {"reward", g.reward.total},
          {"switched", g.switched != 0},
          {"done", g.done != 0},
          {"latency_us", g.latency_us}};
}

nlohmann::json stream_status_json(const uvd::stream_status_t& s) {
  return {{"role", proto::frame_role_name(s.role)},
          {"episode", s.episode},
          {"task_id", s.task_id},
          {"received", s.received},
          {"decoded", s.decoded},
          {"rejected", s.rejected},
          {"dropped", s.dropped},
          {"no_task_frames", s.no_task_frames},
          {"queue_depth", s.queue_depth},
          {"fps", s.fps},
          {"latency_p50_ms", s.latency_p50_ms},
          {"latency_p99_ms", s.latency_p99_ms}};
}

nlohmann::json daemon_json(const uvd::status_t& s, double silent_s) {
  return {{"id", s.daemon_id},
          {"uptime_s", s.uptime_s},
          {"shard_index", s.shard_index},
          {"shard_count", s.shard_count},
          {"stream_patterns", s.stream_patterns},
          {"answers_library", s.answers_library != 0},
          {"encoder", s.encoder},
          {"dim", s.dim},
          {"workers", s.workers},
          {"num_tasks", s.num_tasks},
          {"errors", s.errors},
          {"errors_suppressed", s.errors_suppressed},
          {"num_streams", s.num_streams},
          {"streams_evicted", s.streams_evicted},
          {"silent_s", silent_s}};
}

}  // namespace

ViewState::ViewState(ViewLimits limits) : limits_(limits) {}

ViewState::Stream& ViewState::stream_slot(const std::string& id) {
  auto [it, added] = streams_.try_emplace(id);
  it->second.heard = Clock::now();
  if (added) {
    streams_forgotten_ += forget_stalest(streams_, limits_.max_streams);
    it = streams_.find(id);  // the new one is the freshest: never the one forgotten
  }
  return it->second;
}

std::string ViewState::followed_task(const Stream& s) {
  if (s.goal && !s.goal->task_id.empty()) return s.goal->task_id;
  if (s.status) {
    if (!s.status->task_id.empty()) return s.status->task_id;
    // A demo being recorded: its episode is the task id of its provisional lists.
    if (s.status->role == uvd::frame_t::ROLE_DEMO) return s.status->episode;
  }
  return {};
}

void ViewState::add_frame(const uvd::frame_t& frame) {
  auto image = std::make_shared<const uvd::image_data_t>(frame.image);  // copied off the lock
  const std::lock_guard<std::mutex> lock(mutex_);
  ++frames_seen_;
  Stream& s = stream_slot(frame.stream);
  s.frame = std::move(image);
  ++s.frame_seq;
  s.frame_index = frame.frame_index;
  s.frame_episode = frame.episode;
  s.frame_role = frame.role;
}

void ViewState::add_goal(const uvd::goal_t& goal) {
  const std::lock_guard<std::mutex> lock(mutex_);
  ++goals_seen_;
  Stream& s = stream_slot(goal.stream);
  if (s.goal && (s.goal->episode != goal.episode || s.goal->task_id != goal.task_id))
    s.curve.clear();
  s.curve.push_back({goal.frame_index, goal.distance, goal.normalized_distance, goal.reward.total});
  while (s.curve.size() > static_cast<std::size_t>(std::max(limits_.history, 1)))
    s.curve.pop_front();
  s.goal = goal;
  ++s.goals;
}

void ViewState::add_status(const uvd::status_t& status) {
  uvd::status_t head = status;
  head.streams.clear();
  const std::lock_guard<std::mutex> lock(mutex_);
  ++heartbeats_seen_;
  daemons_[status.daemon_id] = {std::move(head), Clock::now()};
  forget_stalest(daemons_, limits_.max_streams);
  for (const auto& st : status.streams) {
    Stream& s = stream_slot(st.stream);
    s.status = st;
    s.daemon_id = status.daemon_id;
  }
}

void ViewState::add_error(const uvd::error_t& e) {
  nlohmann::json json = {{"utime", e.utime},     {"stream", e.stream},
                         {"episode", e.episode}, {"frame_index", e.frame_index},
                         {"channel", e.channel}, {"code", e.code},
                         {"text", e.text}};
  const std::lock_guard<std::mutex> lock(mutex_);
  ++errors_seen_;
  errors_.push_back(std::move(json));
  while (errors_.size() > static_cast<std::size_t>(std::max(limits_.max_errors, 1)))
    errors_.pop_front();
}

void ViewState::add_fault(const std::string& channel, const std::string& what) {
  uvd::error_t e{};
  e.utime = bus::now_utime();
  e.frame_index = -1;
  e.channel = channel;
  e.code = "viewer";
  e.text = what;
  add_error(e);
}

void ViewState::add_subgoals(const uvd::subgoals_t& list) {
  Task task;
  task.is_final = list.is_final != 0;
  task.num_frames = list.num_frames;
  task.subgoal_frames = list.subgoal_frames;
  for (const auto& t : list.thumbnails)
    task.thumbnails.push_back(std::make_shared<const uvd::image_data_t>(t));
  task.heard = Clock::now();
  const std::lock_guard<std::mutex> lock(mutex_);
  auto it = tasks_.find(list.episode);
  // A late provisional list never replaces the final one.
  if (it != tasks_.end() && it->second.is_final && !task.is_final) return;
  tasks_[list.episode] = std::move(task);
  forget_stalest(tasks_, limits_.max_tasks);
}

std::vector<std::string> ViewState::missing_tasks() const {
  std::set<std::string> missing;
  const std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [id, s] : streams_) {
    const std::string task = followed_task(s);
    if (task.empty() || tasks_.count(task) != 0) continue;
    if (s.status && s.status->role == uvd::frame_t::ROLE_DEMO) continue;  // not stored yet
    missing.insert(task);
  }
  return {missing.begin(), missing.end()};
}

nlohmann::json ViewState::snapshot() const {
  // Copies under the lock (no images, only their pointers), JSON after it.
  std::map<std::string, Stream> streams;
  std::map<std::string, Daemon> daemons;
  std::map<std::string, std::pair<bool, std::pair<int, std::vector<int>>>> tasks;
  std::deque<nlohmann::json> errors;
  nlohmann::json viewer;
  const Clock::time_point now = Clock::now();
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    streams = streams_;
    daemons = daemons_;
    for (const auto& [id, t] : tasks_) tasks[id] = {t.is_final, {t.num_frames, t.subgoal_frames}};
    errors = errors_;
    viewer = {{"frames", frames_seen_},
              {"goals", goals_seen_},
              {"heartbeats", heartbeats_seen_},
              {"errors", errors_seen_},
              {"streams_forgotten", streams_forgotten_},
              {"history", limits_.history}};
  }
  nlohmann::json out;
  out["viewer"] = std::move(viewer);
  out["daemons"] = nlohmann::json::array();
  for (const auto& [id, d] : daemons)
    out["daemons"].push_back(daemon_json(d.status, seconds_between(d.heard, now)));
  out["streams"] = nlohmann::json::array();
  for (const auto& [id, s] : streams) {
    nlohmann::json j = {{"stream", id},
                        {"daemon", s.daemon_id},
                        {"task_id", followed_task(s)},
                        {"age_s", seconds_between(s.heard, now)},
                        {"goals", s.goals}};
    j["frame"] = nullptr;
    if (s.frame) {
      j["frame"] = {{"seq", s.frame_seq},
                    {"frame_index", s.frame_index},
                    {"episode", s.frame_episode},
                    {"role", proto::frame_role_name(s.frame_role)},
                    {"encoding", encoding_name(s.frame->encoding)},
                    {"width", s.frame->width},
                    {"height", s.frame->height},
                    {"bytes", s.frame->size}};
    }
    j["goal"] = s.goal ? goal_json(*s.goal) : nlohmann::json(nullptr);
    j["status"] = s.status ? stream_status_json(*s.status) : nlohmann::json(nullptr);
    nlohmann::json curve = {{"frame_index", nlohmann::json::array()},
                            {"distance", nlohmann::json::array()},
                            {"normalized_distance", nlohmann::json::array()},
                            {"reward", nlohmann::json::array()}};
    for (const CurvePoint& p : s.curve) {
      curve["frame_index"].push_back(p.frame_index);
      curve["distance"].push_back(p.distance);
      curve["normalized_distance"].push_back(p.normalized_distance);
      curve["reward"].push_back(p.reward);
    }
    j["curve"] = std::move(curve);
    out["streams"].push_back(std::move(j));
  }
  out["tasks"] = nlohmann::json::object();
  for (const auto& [id, t] : tasks)
    out["tasks"][id] = {
        {"is_final", t.first}, {"num_frames", t.second.first}, {"subgoal_frames", t.second.second}};
  out["errors"] = nlohmann::json::array();
  for (auto& e : errors) out["errors"].push_back(std::move(e));
  return out;
}

SharedImage ViewState::frame(const std::string& stream) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = streams_.find(stream);
  return it == streams_.end() ? nullptr : it->second.frame;
}

SharedImage ViewState::thumbnail(const std::string& task_id, int index) const {
  const std::lock_guard<std::mutex> lock(mutex_);
  const auto it = tasks_.find(task_id);
  if (it == tasks_.end() || index < 0 ||
      static_cast<std::size_t>(index) >= it->second.thumbnails.size())
    return nullptr;
  return it->second.thumbnails[static_cast<std::size_t>(index)];
}

}  // namespace uvd::cli
