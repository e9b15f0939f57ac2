#pragma once
/// @file The daemon the message fuzz targets feed: uvdd in-process on a memq:// bus with the
/// pixel encoder and a task library (holding kTaskId) in a temporary directory. Each execution
/// starts a fresh daemon, so an input that crashes it does so on its own when replayed. With
/// UVD_FUZZ_VERBOSE set in the environment, what the daemon answers is printed (errors in full,
/// embeddings and goals counted), to see which path an input takes.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "daemon/bus/bus.h"
#include "daemon/encode/encoder.h"
#include "daemon/uvdd/config.h"
#include "daemon/uvdd/task_store.h"
#include "proto_lcm/channels.h"

namespace uvd::fuzz {

/// Bytes to publish on a channel.
struct Published {
  std::string channel;
  std::vector<std::uint8_t> bytes;
};

/// The bus, encoder and library shared by every execution of one fuzz target.
class FuzzDaemon {
 public:
  /// `name` names the temporary directory; `tweak` adjusts the config (e.g. --bot-core).
  explicit FuzzDaemon(const std::string& name,
                      const std::function<void(uvdd::Config&)>& tweak = {});
  ~FuzzDaemon();
  FuzzDaemon(const FuzzDaemon&) = delete;
  FuzzDaemon& operator=(const FuzzDaemon&) = delete;

  /// One execution: starts a daemon, publishes `messages` in order, lets it take every one in,
  /// then stops it, which finishes every queued job first.
  void run(const std::vector<Published>& messages);
  /// One execution of a frame input: `bytes` on `channel` after BEGIN_DEMO on stream
  /// kDemoStream and SET_TASK kTaskId on kLiveStream, so that a frame reaches the demo
  /// recorder or the live follower.
  void run_with_demo_and_task(const std::string& channel, const std::uint8_t* bytes,
                              std::size_t size);

  /// The daemon's channels.
  const proto::Channels& channels() const { return channels_; }
  /// The encoder (to make valid messages).
  encode::Encoder& encoder() { return *encoder_; }

 private:
  std::filesystem::path dir_;
  uvdd::Config config_;
  proto::Channels channels_;
  std::unique_ptr<bus::Bus> bus_;
  std::unique_ptr<encode::Encoder> encoder_;
  std::unique_ptr<uvdd::TaskStore> store_;
  std::vector<bus::Subscription> listeners_;  // UVD_FUZZ_VERBOSE only
};

}  // namespace uvd::fuzz
