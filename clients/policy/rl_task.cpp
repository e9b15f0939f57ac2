#include "clients/policy/rl_task.h"

#include <stdexcept>

#include "proto_lcm/image_codec.h"
#include "sim/episode.h"
#include "sim/episode_folder.h"

namespace uvd::policy {

TaskDemo load_task_demo(const std::string& folder, encode::Encoder& encoder,
                        const DecomposeParams& params) {
  sim::Episode episode;
  try {
    episode = sim::read_episode(folder);
  } catch (const std::exception& e) {
    throw std::invalid_argument("--task-demo: " + folder + ": " + e.what());
  }
  if (episode.frames.empty())
    throw std::invalid_argument("--task-demo: " + folder + ": the episode has no frames");
  if (episode.order.empty())
    throw std::invalid_argument("--task-demo: " + folder + ": meta.json names no task order");
  TaskDemo demo;
  std::vector<cv::Mat> decoded;
  decoded.reserve(episode.frames.size());
  for (const cv::Mat& frame : episode.frames) {
    demo.wire_frames.push_back(proto::wire_image(frame));
    decoded.push_back(proto::decode(demo.wire_frames.back()));
  }
  demo.folder = folder;
  demo.order = episode.order;
  demo.width = episode.frames.front().cols;
  demo.height = episode.frames.front().rows;
  demo.embeddings = encoder.encode(decoded);
  demo.subgoals = decompose(demo.embeddings, params);
  demo.subgoal_embeddings.resize(static_cast<Eigen::Index>(demo.subgoals.size()),
                                 demo.embeddings.cols());
  for (std::size_t k = 0; k < demo.subgoals.size(); ++k)
    demo.subgoal_embeddings.row(static_cast<Eigen::Index>(k)) =
        demo.embeddings.row(demo.subgoals[k]);
  return demo;
}

}  // namespace uvd::policy
