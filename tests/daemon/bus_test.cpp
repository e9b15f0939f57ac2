/// @file The bus over real LCM (memq://): typed messages, faults never reach LCM.

#include "daemon/bus/bus.h"

#include <gtest/gtest.h>

#include "uvd/error_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::bus {
namespace {

struct Recorder {
  std::vector<uvd::frame_t> frames;
  void on_frame(const uvd::frame_t& f, const Received&) { frames.push_back(f); }
};

TEST(Bus, TypedMessagesArriveOnTheirChannel) {
  auto bus = make_lcm_bus("memq://");
  Recorder recorder;
  bus->subscribe("FRAMES", &Recorder::on_frame, &recorder);
  uvd::frame_t f{};
  f.stream = "cam";
  f.frame_index = 7;
  f.image.data = {1, 2, 3};
  f.image.size = 3;
  bus->publish("FRAMES", f);
  bus->publish("OTHER", f);
  EXPECT_GE(bus->handle(100), 1);
  ASSERT_EQ(recorder.frames.size(), 1u);
  EXPECT_EQ(recorder.frames[0].stream, "cam");
  EXPECT_EQ(recorder.frames[0].image.data, (std::vector<std::uint8_t>{1, 2, 3}));
}

TEST(Bus, ThrowingHandlersAndUndecodableMessagesBecomeFaults) {
  auto bus = make_lcm_bus("memq://");
  std::vector<std::string> faults;
  bus->set_fault_handler([&](const Received& r, const std::string& what) {
    faults.push_back(r.channel + ": " + what);
  });
  int calls = 0;
  bus->subscribe<uvd::frame_t>("F", [&](const uvd::frame_t& f, const Received&) {
    ++calls;
    if (f.frame_index < 0) throw std::runtime_error("negative");
  });
  uvd::frame_t bad{};
  bad.frame_index = -1;
  bus->publish("F", bad);
  uvd::error_t other_type{};
  bus->publish("F", other_type);
  uvd::frame_t good{};
  good.frame_index = 1;
  bus->publish("F", good);
  EXPECT_EQ(bus->handle(100), 3);
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_NE(faults[0].find("negative"), std::string::npos) << faults[0];
  EXPECT_NE(faults[1].find("cannot decode a frame_t"), std::string::npos) << faults[1];
}

TEST(Bus, BadUrlIsAnError) { EXPECT_THROW(make_lcm_bus("nosuch://x"), std::runtime_error); }

}  // namespace
}  // namespace uvd::bus
