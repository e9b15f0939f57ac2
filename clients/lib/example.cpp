/// @file Example robot-stack loop with the uvd client library: record a demo from a video or
/// an image folder, then replay it as a live stream that follows the new task, printing the
/// goal and reward uvdd returns for every frame.
///
///   uvd_client_example --video demo.mp4 --stream cam0 --task demo-1

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>
#include <vector>

#include "clients/lib/uvd_client.h"
#include "daemon/encode/frame_source.h"
#include "daemon/options/last_resort.h"
#include "proto_lcm/lcm_url.h"

namespace {

// The example; main() adds the last-resort handler (for errors outside its own try).
int run(int argc, char** argv) {
  CLI::App app{"uvd client example: record a demo, then follow it live"};
  std::string video, frames, stream = "example", task = "example-demo";
  std::string url = uvd::proto::default_lcm_url(), prefix = uvd::proto::kDefaultPrefix;
  app.add_option("--video", video, "demo video");
  app.add_option("--frames", frames, "folder of demo images");
  app.add_option("--stream", stream, "stream id")->capture_default_str();
  app.add_option("--task", task, "task id for the recorded demo")->capture_default_str();
  app.add_option("--lcm-url", url, "LCM URL")->capture_default_str();
  app.add_option("--prefix", prefix, "uvdd channel prefix")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (video.empty() == frames.empty()) {
    std::cerr << "give exactly one of --video or --frames\n";
    return 2;
  }
  try {
    // Read the demo once; it is sent twice (as the demo, then as a live rollout).
    auto source =
        video.empty() ? uvd::encode::open_frames_dir(frames) : uvd::encode::open_video(video);
    std::vector<cv::Mat> images;
    while (auto frame = source->next()) images.push_back(frame->rgb);

    uvd::client::Client client({url, prefix});
    client.begin_demo(stream, task);
    for (int t = 0; t < static_cast<int>(images.size()); ++t)
      client.send_frame(stream, task, t, uvd::client::Role::kDemo, images[t]);
    // END_DEMO, repeated until the final list comes: either may be lost on the way.
    const uvd::subgoals_t subgoals =
        client.finish_demo(stream, task, static_cast<int>(images.size()));
    std::cout << "demo '" << task << "': " << subgoals.num_frames << " frames, subgoals";
    for (int g : subgoals.subgoals) std::cout << " " << g;
    std::cout << (subgoals.stored ? " (stored)\n" : " (NOT stored)\n");

    client.follow_task(stream, task);
    for (int t = 0; t < static_cast<int>(images.size()); ++t) {
      client.send_frame(stream, "rollout", t, uvd::client::Role::kLive, images[t]);
      const uvd::goal_t goal = client.wait_goal(stream, "rollout", t);
      std::cout << "frame " << t << ": goal " << goal.next_goal_index << "/" << goal.num_goals
                << " dn " << goal.normalized_distance << " reward " << goal.reward.total
                << (goal.done ? " done" : "") << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "uvd_client_example: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return uvd::options::run_main("uvd_client_example", [&] { return run(argc, argv); });
}
