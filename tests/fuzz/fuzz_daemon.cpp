/// @file FuzzDaemon: a fresh uvdd per execution over a shared memq:// bus and library.

#include "tests/fuzz/fuzz_daemon.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <iostream>

#include "daemon/uvdd/daemon.h"
#include "tests/fuzz/fuzz_inputs.h"
#include "uvd/embedding_t.hpp"
#include "uvd/error_t.hpp"
#include "uvd/goal_t.hpp"

namespace uvd::fuzz {
namespace {

// Raw bytes in the shape of an lcm-gen message, so that Bus::publish sends them unchanged.
struct RawBytes {
  const std::vector<std::uint8_t>& bytes;
  std::int64_t getEncodedSize() const { return static_cast<std::int64_t>(bytes.size()); }
  int encode(void* buffer, int offset, int /*max_length*/) const {
    if (!bytes.empty())
      std::memcpy(static_cast<char*>(buffer) + offset, bytes.data(), bytes.size());
    return static_cast<int>(bytes.size());
  }
};

// /dev/shm if there is one: the library fsyncs every task it writes (END_DEMO, and the
// re-stored kTaskId after a DELETE_TASK), which costs milliseconds on a disk.
std::filesystem::path scratch_directory() {
  const std::filesystem::path shm = "/dev/shm";
  return std::filesystem::is_directory(shm) ? shm : std::filesystem::temp_directory_path();
}

}  // namespace

FuzzDaemon::FuzzDaemon(const std::string& name, const std::function<void(uvdd::Config&)>& tweak)
    : dir_(scratch_directory() / ("uvd_fuzz_" + name + "_" + std::to_string(::getpid()))),
      config_(uvdd::default_config()) {
  spdlog::set_level(spdlog::level::off);
  std::filesystem::remove_all(dir_);
  config_.data_dir = dir_.string();
  config_.log_level = "off";
  config_.workers = 1;
  if (tweak) tweak(config_);
  channels_ = proto::Channels(config_.prefix);
  bus_ = bus::make_lcm_bus("memq://");
  encoder_ = encode::make_encoder(config_.encoder);
  store_ = std::make_unique<uvdd::TaskStore>(dir_);
  if (std::getenv("UVD_FUZZ_VERBOSE") == nullptr) return;
  listeners_.push_back(bus_->subscribe<uvd::error_t>(
      channels_.error, [](const uvd::error_t& e, const bus::Received&) {
        std::cout << "  error " << e.code << " (stream '" << e.stream << "'): " << e.text << "\n";
      }));
  listeners_.push_back(bus_->subscribe<uvd::embedding_t>(
      channels_.embedding, [](const uvd::embedding_t& e, const bus::Received&) {
        std::cout << "  embedding of stream '" << e.stream << "' frame " << e.frame_index << "\n";
      }));
  listeners_.push_back(
      bus_->subscribe<uvd::goal_t>(channels_.goal, [](const uvd::goal_t& g, const bus::Received&) {
        std::cout << "  goal for stream '" << g.stream << "'\n";
      }));
}

FuzzDaemon::~FuzzDaemon() {
  listeners_.clear();
  store_.reset();
  std::filesystem::remove_all(dir_);
}

void FuzzDaemon::run(const std::vector<Published>& messages) {
  // A DELETE_TASK may have removed it.
  if (!store_->contains(kTaskId)) store_->put(test_task(*encoder_, kTaskId));
  {
    uvdd::Daemon daemon(config_, *bus_, *encoder_, *store_);
    for (const Published& m : messages) bus_->publish(m.channel, RawBytes{m.bytes});
    daemon.poll(0);  // takes in every message waiting
  }
  bus_->handle(0);  // what the workers published (to the listeners, if any)
}

void FuzzDaemon::run_with_demo_and_task(const std::string& channel, const std::uint8_t* bytes,
                                        std::size_t size) {
  static const std::vector<std::uint8_t> begin_demo =
      encoded(control_message(kDemoStream, uvd::control_t::COMMAND_BEGIN_DEMO, kDemoEpisode));
  static const std::vector<std::uint8_t> set_task =
      encoded(control_message(kLiveStream, uvd::control_t::COMMAND_SET_TASK, "", kTaskId));
  run({{channels_.control, begin_demo},
       {channels_.control, set_task},
       {channel, std::vector<std::uint8_t>(bytes, bytes + size)}});
}

}  // namespace uvd::fuzz
