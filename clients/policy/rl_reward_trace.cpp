#include "clients/policy/rl_reward_trace.h"

#include <fmt/format.h>

#include <fstream>
#include <stdexcept>

namespace uvd::policy {
namespace {

class TracedRewards : public EnvRewards {
 public:
  TracedRewards(EnvRewards& inner, const std::string& path)
      : inner_(inner), path_(path), out_(path) {
    out_ << "env,episode,frame,goal,next_goal,reward\n";
    if (!out_) throw std::runtime_error("--reward-trace: " + path + ": cannot write");
  }

  std::vector<EnvReward> observe(const std::vector<EnvObservation>& observations,
                                 const Embeddings& embeddings) override {
    std::vector<EnvReward> rewards = inner_.observe(observations, embeddings);
    for (std::size_t k = 0; k < observations.size(); ++k) {
      const EnvObservation& o = observations[k];
      const EnvReward& r = rewards[k];
      out_ << fmt::format("{},{},{},{},{},{:.17g}\n", o.env, o.episode, o.frame, r.goal,
                          r.next_goal, r.reward);
    }
    out_.flush();
    if (!out_) throw std::runtime_error("--reward-trace: " + path_ + ": cannot write");
    return rewards;
  }

 private:
  EnvRewards& inner_;
  std::string path_;
  std::ofstream out_;
};

}  // namespace

std::unique_ptr<EnvRewards> make_traced_rewards(EnvRewards& inner, const std::string& path) {
  return std::make_unique<TracedRewards>(inner, path);
}

}  // namespace uvd::policy
