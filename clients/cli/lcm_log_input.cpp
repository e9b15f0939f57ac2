/// @file Reading one stream's demonstration back from an LCM log (lcm::LogFile).

#include "clients/cli/lcm_log_input.h"

#include <fmt/format.h>

#include <iostream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <set>

#include "bot_core/image_t.hpp"
#include "clients/cli/commands.h"
#include "proto_lcm/image_codec.h"
#include "uvd/control_t.hpp"
#include "uvd/frame_embedding_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::cli {
namespace {

// Decodes `event` as `Message` if it is one (the LCM fingerprint matches, the bytes decode).
template <typename Message>
bool decode(const lcm::LogEvent& event, Message& message) {
  return message.decode(event.data, 0, event.datalen) == event.datalen;
}

// What one episode accumulates while the log is read.
struct Collecting {
  LoggedEpisode episode;
  std::vector<float> values;  // frame_embedding_t rows, dim each
  int dim = 0;
  bool has_frames = false;
  bool has_embeddings = false;

  bool admits(int frame_index) const {
    return episode.frame_indices.empty() || frame_index > episode.frame_indices.back();
  }
  void add_frame(int frame_index, std::int64_t utime, uvd::image_data_t image) {
    if (!admits(frame_index)) return;
    has_frames = true;
    episode.frame_indices.push_back(frame_index);
    episode.utimes.push_back(utime);
    episode.images.push_back(std::move(image));
  }
  void add_embedding(const uvd::frame_embedding_t& m) {
    if (!admits(m.frame_index)) return;
    if (has_embeddings && (m.encoder != episode.encoder || m.dim != dim))
      throw InputError(fmt::format(
          "--lcm-log: frame {} of episode '{}' is embedding '{}' (dim {}), not '{}' (dim {}) as "
          "the episode's earlier frames; uvdd never mixes them",
          m.frame_index, episode.episode, m.encoder, m.dim, episode.encoder, dim));
    has_embeddings = true;
    episode.encoder = m.encoder;
    episode.encoder_name = m.encoder_name;
    dim = m.dim;
    episode.frame_indices.push_back(m.frame_index);
    episode.utimes.push_back(m.utime);
    values.insert(values.end(), m.values.begin(), m.values.end());
  }
};

std::string listing(const std::vector<std::unique_ptr<Collecting>>& groups) {
  std::string out;
  for (const auto& g : groups)
    out += fmt::format("{}'{}' ({}, {} frames)", out.empty() ? "" : ", ", g->episode.episode,
                       g->episode.demo ? "demo" : "live", g->episode.frame_indices.size());
  return out;
}

class LoggedFrameSource : public encode::FrameSource {
 public:
  LoggedFrameSource(std::shared_ptr<const LoggedEpisode> episode, proto::DecodeLimits limits)
      : episode_(std::move(episode)), limits_(limits) {}

  std::optional<encode::Frame> next() override {
    while (next_ < episode_->images.size()) {
      const std::size_t i = next_++;
      encode::Frame frame;
      frame.index = episode_->frame_indices[i];
      frame.time_s = episode_->time_s(i);
      try {
        frame.rgb = proto::decode(episode_->images[i], limits_);
      } catch (const proto::DecodeError& e) {
        // uvdd refused it too (decode_failed) and recorded the frame missing.
        std::cerr << "uvd decompose: warning: " << episode_->description << " frame " << frame.index
                  << " left out, as uvdd does: " << e.what() << "\n";
        continue;
      }
      return frame;
    }
    return std::nullopt;
  }
  std::optional<double> fps() const override { return std::nullopt; }
  std::optional<int> frame_count() const override {
    return static_cast<int>(episode_->images.size());
  }
  const std::string& description() const override { return episode_->description; }

 private:
  std::shared_ptr<const LoggedEpisode> episode_;
  proto::DecodeLimits limits_;
  std::size_t next_ = 0;
};

}  // namespace

std::optional<double> LoggedEpisode::time_s(std::size_t i) const {
  if (i >= utimes.size() || utimes[i] < utimes.front()) return std::nullopt;
  return static_cast<double>(utimes[i] - utimes.front()) / 1e6;
}

void add_lcm_log_options(CLI::App* command, LcmLogOptions& options) {
  command
      ->add_option("--lcm-log", options.path,
                   "lcm-logger file: decompose --stream's frames (frame_t, frame_embedding_t, "
                   "bot_core.image_t with --bot-core) as uvdd received them")
      ->check(CLI::ExistingFile);
  command->add_option("--stream", options.stream, "With --lcm-log: the stream id");
  command->add_option("--episode", options.episode,
                      "With --lcm-log: the demo (or live episode) of --stream, if it has several");
  command->add_option("--bot-core", options.bot_core_channel,
                      "With --lcm-log: bot_core.image_t on this channel are --stream's frames "
                      "(as uvdd --bot-core CHANNEL=STREAM), demos between BEGIN_DEMO and END_DEMO");
}

std::shared_ptr<const LoggedEpisode> read_lcm_log(const LcmLogOptions& options) {
  if (options.stream.empty()) throw InputError("--lcm-log: give --stream ID");
  lcm::LogFile log(options.path, "r");
  if (!log.good()) throw InputError("--lcm-log: cannot read '" + options.path + "'");

  std::vector<std::unique_ptr<Collecting>> groups;
  std::map<std::pair<bool, std::string>, Collecting*> by_key;  // (demo, episode)
  const auto group = [&](bool demo, const std::string& episode) -> Collecting& {
    Collecting*& g = by_key[{demo, episode}];
    if (g == nullptr) {
      groups.push_back(std::make_unique<Collecting>());
      g = groups.back().get();
      g->episode.episode = episode;
      g->episode.demo = demo;
    }
    return *g;
  };
  std::set<std::string> streams;  // every stream seen, for the message when --stream has none
  std::optional<std::string> auto_demo;  // bot_core numbering, as uvdd's next_auto_frame()
  int auto_demo_index = 0;
  int auto_live_index = 0;
  int events = 0;
  bool is_log = false;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    is_log = true;
    ++events;
    uvd::frame_t frame;
    uvd::frame_embedding_t embedding;
    uvd::control_t control;
    bot_core::image_t image;
    if (decode(*event, frame)) {
      streams.insert(frame.stream);
      if (frame.stream != options.stream) continue;
      if (frame.role != uvd::frame_t::ROLE_DEMO && frame.role != uvd::frame_t::ROLE_LIVE) continue;
      group(frame.role == uvd::frame_t::ROLE_DEMO, frame.episode)
          .add_frame(frame.frame_index, frame.utime, std::move(frame.image));
    } else if (decode(*event, embedding)) {
      streams.insert(embedding.stream);
      if (embedding.stream != options.stream) continue;
      if (embedding.role != uvd::frame_t::ROLE_DEMO && embedding.role != uvd::frame_t::ROLE_LIVE)
        continue;
      group(embedding.role == uvd::frame_t::ROLE_DEMO, embedding.episode).add_embedding(embedding);
    } else if (decode(*event, control)) {
      if (control.stream != options.stream) continue;
      if (control.command == uvd::control_t::COMMAND_BEGIN_DEMO) {
        auto_demo = control.episode;
        auto_demo_index = 0;
      } else if ((control.command == uvd::control_t::COMMAND_END_DEMO &&
                  auto_demo == control.episode) ||
                 control.command == uvd::control_t::COMMAND_RESET) {
        auto_demo.reset();
      }
    } else if (!options.bot_core_channel.empty() && event->channel == options.bot_core_channel &&
               decode(*event, image)) {
      streams.insert(options.stream);
      const bool demo = auto_demo.has_value();
      const int index = demo ? auto_demo_index++ : auto_live_index++;
      try {
        group(demo, demo ? *auto_demo : "")
            .add_frame(index, image.utime, proto::from_bot_core(image));
      } catch (const std::exception& e) {
        std::cerr << "uvd decompose: warning: bot_core.image_t frame " << index
                  << " left out, as uvdd does: " << e.what() << "\n";
      }
    }
  }
  if (!is_log) throw InputError("--lcm-log: '" + options.path + "' holds no LCM log events");
  for (auto& g : groups) {
    if (g->has_frames && g->has_embeddings)
      throw InputError(fmt::format(
          "--lcm-log: episode '{}' of stream '{}' mixes frames and embeddings; uvdd refuses "
          "that (encoder_mismatch)",
          g->episode.episode, options.stream));
  }

  Collecting* chosen = nullptr;
  if (!options.episode.empty()) {
    for (const bool demo : {true, false}) {
      const auto it = by_key.find({demo, options.episode});
      if (it != by_key.end()) {
        chosen = it->second;
        break;
      }
    }
    if (chosen == nullptr)
      throw InputError(fmt::format("--episode: stream '{}' has no episode '{}' in {} (it has: {})",
                                   options.stream, options.episode, options.path,
                                   groups.empty() ? "none" : listing(groups)));
  } else {
    std::vector<Collecting*> demos;
    for (auto& g : groups)
      if (g->episode.demo) demos.push_back(g.get());
    if (demos.size() == 1) {
      chosen = demos.front();
    } else if (demos.empty() && groups.size() == 1) {
      chosen = groups.front().get();
    } else if (!groups.empty()) {
      throw InputError(
          fmt::format("--episode: stream '{}' has several episodes in {}: {}; name one",
                      options.stream, options.path, listing(groups)));
    }
  }
  if (chosen == nullptr || chosen->episode.frame_indices.empty()) {
    std::string seen;
    for (const auto& s : streams) seen += (seen.empty() ? "'" : ", '") + s + "'";
    throw InputError(fmt::format(
        "--stream: no frame of stream '{}' in {} ({} events; streams: {}){}", options.stream,
        options.path, events, seen.empty() ? "none" : seen,
        options.bot_core_channel.empty() ? "; bot_core.image_t frames need --bot-core CHANNEL"
                                         : ""));
  }
  auto out = std::make_shared<LoggedEpisode>(std::move(chosen->episode));
  if (chosen->has_embeddings) {
    const int rows = static_cast<int>(out->frame_indices.size());
    out->embeddings = Eigen::Map<const Embeddings>(chosen->values.data(), rows, chosen->dim);
  }
  out->description =
      fmt::format("{} stream '{}' episode '{}'", options.path, options.stream, out->episode);
  return out;
}

std::unique_ptr<encode::FrameSource> logged_frames(std::shared_ptr<const LoggedEpisode> episode,
                                                   const proto::DecodeLimits& limits) {
  return std::make_unique<LoggedFrameSource>(std::move(episode), limits);
}

}  // namespace uvd::cli
