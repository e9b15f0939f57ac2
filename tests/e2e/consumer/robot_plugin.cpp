// Uses the installed client library the way a robot stack would.
#include "robot_plugin.h"

#include <uvd/client.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <string>

namespace {

// A red square sliding right, then down: two phases for the decomposition to find.
cv::Mat frame(int i) {
  cv::Mat rgb(96, 128, CV_8UC3, cv::Scalar(40, 40, 40));
  const int x = i < 20 ? 4 * i : 80;
  const int y = i < 20 ? 8 : 8 + 3 * (i - 20);
  cv::rectangle(rgb, cv::Rect(x, y, 24, 24), cv::Scalar(230, 30, 30), cv::FILLED);
  return rgb;
}

}  // namespace

int record_and_follow(const char* url, const char* task) {
  try {
    uvd::client::ClientOptions options;
    options.lcm_url = url;
    uvd::client::Client client(options);
    client.wait_status(std::chrono::seconds(10));  // uvdd is up (its 1 Hz heartbeat)
    const std::string demo_stream = std::string("demo-") + task;
    constexpr int kFrames = 40;
    client.begin_demo(demo_stream, task);
    for (int i = 0; i < kFrames; ++i)
      client.send_frame(demo_stream, task, i, uvd::client::Role::kDemo, frame(i));
    const uvd::subgoals_t subgoals = client.finish_demo(demo_stream, task, kFrames);
    std::printf("consumer: task %s stored=%d with %d subgoals at frames", task,
                static_cast<int>(subgoals.stored), subgoals.num_subgoals);
    for (const int f : subgoals.subgoal_frames) std::printf(" %d", f);
    std::printf("\n");
    if (!subgoals.stored || subgoals.num_subgoals < 1) return 1;

    const std::string live = std::string("live-") + task;
    client.follow_task(live, task);
    int goals = 0;
    for (int i = 0; i < kFrames; i += 4) {
      client.send_frame(live, "rollout", i, uvd::client::Role::kLive, frame(i));
      const uvd::goal_t goal = client.wait_goal(live, "rollout", i);
      if (goal.num_goals != subgoals.num_subgoals || !std::isfinite(goal.reward.total)) return 1;
      ++goals;
      std::printf("consumer: frame %d goal %d/%d reward %.4f\n", i, goal.goal_index, goal.num_goals,
                  goal.reward.total);
    }
    return goals == kFrames / 4 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
