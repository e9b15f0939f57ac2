/// @file The bus over real LCM (memq://): typed messages on exact channel names, faults never
/// reach LCM, and subscriptions that end when their handle is dropped.

#include "daemon/bus/bus.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "uvd/error_t.hpp"
#include "uvd/frame_t.hpp"

namespace uvd::bus {
namespace {

struct Recorder {
  std::vector<uvd::frame_t> frames;
  void on_frame(const uvd::frame_t& f, const Received&) { frames.push_back(f); }
};

uvd::frame_t frame(int index) {
  uvd::frame_t f{};
  f.frame_index = index;
  return f;
}

// Every message waiting on `bus`, handled.
int drain(Bus& bus) {
  int handled = 0;
  for (int n; (n = bus.handle(20)) > 0;) handled += n;
  return handled;
}

TEST(Bus, TypedMessagesArriveOnTheirChannel) {
  auto bus = make_lcm_bus("memq://");
  Recorder recorder;
  const Subscription subscription = bus->subscribe("FRAMES", &Recorder::on_frame, &recorder);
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
  const Subscription subscription =
      bus->subscribe<uvd::frame_t>("F", [&](const uvd::frame_t& f, const Received&) {
        ++calls;
        if (f.frame_index < 0) throw std::runtime_error("negative");
      });
  bus->publish("F", frame(-1));
  uvd::error_t other_type{};
  bus->publish("F", other_type);
  bus->publish("F", frame(1));
  EXPECT_EQ(bus->handle(100), 3);
  EXPECT_EQ(calls, 2);
  ASSERT_EQ(faults.size(), 2u);
  EXPECT_NE(faults[0].find("negative"), std::string::npos) << faults[0];
  EXPECT_NE(faults[1].find("cannot decode a frame_t"), std::string::npos) << faults[1];
}

TEST(Bus, BadUrlIsAnError) { EXPECT_THROW(make_lcm_bus("nosuch://x"), std::runtime_error); }

TEST(Bus, ChannelNamesAreExactNotPatterns) {
  auto bus = make_lcm_bus("memq://");
  std::vector<std::string> heard;
  const auto record = [&](const uvd::frame_t&, const Received& r) { heard.push_back(r.channel); };
  const Subscription plus = bus->subscribe<uvd::frame_t>("A.B+C", record);
  const std::string every_metacharacter = "a.b[c]d\\e(f)g*h+i?j{2}k|l^m$n";
  const Subscription all = bus->subscribe<uvd::frame_t>(every_metacharacter, record);
  // Each of these would match "A.B+C" read as a regular expression.
  for (const char* channel : {"A.B+C", "AxBC", "A.BC", "A.BBC", "AxB+C", "A.B+C"})
    bus->publish(channel, frame(0));
  bus->publish(every_metacharacter, frame(0));
  drain(*bus);
  EXPECT_EQ(heard, (std::vector<std::string>{"A.B+C", "A.B+C", every_metacharacter}));
}

TEST(Bus, ADroppedSubscriptionIsNeverCalledAgain) {
  auto bus = make_lcm_bus("memq://");
  int kept_calls = 0, dropped_calls = 0, reset_calls = 0, replaced_calls = 0;
  const Subscription kept = bus->subscribe<uvd::frame_t>(
      "F", [&](const uvd::frame_t&, const Received&) { ++kept_calls; });
  Subscription reset = bus->subscribe<uvd::frame_t>(
      "F", [&](const uvd::frame_t&, const Received&) { ++reset_calls; });
  Subscription replaced = bus->subscribe<uvd::frame_t>(
      "F", [&](const uvd::frame_t&, const Received&) { ++replaced_calls; });
  {
    const Subscription dropped = bus->subscribe<uvd::frame_t>(
        "F", [&](const uvd::frame_t&, const Received&) { ++dropped_calls; });
    bus->publish("F", frame(1));  // waiting in the bus when its subscriber goes
  }
  reset.reset();
  replaced = Subscription();
  bus->publish("F", frame(2));
  EXPECT_EQ(drain(*bus), 2);
  EXPECT_EQ(kept_calls, 2);
  EXPECT_EQ(dropped_calls, 0);
  EXPECT_EQ(reset_calls, 0);
  EXPECT_EQ(replaced_calls, 0);
}

TEST(Bus, AMovedSubscriptionStaysSubscribed) {
  auto bus = make_lcm_bus("memq://");
  int calls = 0;
  Subscription first =
      bus->subscribe<uvd::frame_t>("F", [&](const uvd::frame_t&, const Received&) { ++calls; });
  std::vector<Subscription> held;
  held.push_back(std::move(first));
  first.reset();  // the moved-from handle holds nothing
  bus->publish("F", frame(1));
  drain(*bus);
  EXPECT_EQ(calls, 1);
}

TEST(Bus, AHandlerMayDropItsOwnSubscription) {
  auto bus = make_lcm_bus("memq://");
  std::vector<std::string> heard;
  Subscription own;
  // The handler uses its own captured state after dropping its handle, so that state must
  // survive until the handler returns.
  own = bus->subscribe<uvd::frame_t>(
      "F", [&heard, &own, tag = std::string(64, 'x')](const uvd::frame_t&, const Received&) {
        own.reset();
        heard.push_back(tag);
      });
  for (int i = 0; i < 3; ++i) bus->publish("F", frame(i));
  drain(*bus);
  EXPECT_EQ(heard, std::vector<std::string>{std::string(64, 'x')});
}

TEST(Bus, AHandlerMayDropAnotherSubscriptionOfTheSameMessage) {
  auto bus = make_lcm_bus("memq://");
  int first_calls = 0, second_calls = 0;
  Subscription second;
  const Subscription first =
      bus->subscribe<uvd::frame_t>("F", [&](const uvd::frame_t&, const Received&) {
        ++first_calls;
        second.reset();
      });
  second = bus->subscribe<uvd::frame_t>(
      "F", [&](const uvd::frame_t&, const Received&) { ++second_calls; });
  bus->publish("F", frame(1));
  bus->publish("F", frame(2));
  drain(*bus);
  EXPECT_EQ(first_calls, 2);
  EXPECT_EQ(second_calls, 0);
}

TEST(Bus, AHandlerWhoseStateOwnsItsHandleIsFreedOnDrop) {
  auto bus = make_lcm_bus("memq://");
  // The handler's state holds the handle; dropping the handle frees the state, and with it the
  // handle being dropped.
  struct State {
    Subscription self;
  };
  auto state = std::make_shared<State>();
  const std::weak_ptr<State> watch = state;
  state->self = bus->subscribe<uvd::frame_t>(
      "F", [state](const uvd::frame_t&, const Received&) { state->self.reset(); });
  state.reset();
  ASSERT_FALSE(watch.expired());  // only the handler keeps it
  bus->publish("F", frame(1));
  drain(*bus);
  EXPECT_TRUE(watch.expired());
}

TEST(Bus, ABusMayGoWhileAHandlerOwnsAHandle) {
  auto bus = make_lcm_bus("memq://");
  struct State {
    Subscription self;
  };
  auto state = std::make_shared<State>();
  const std::weak_ptr<State> watch = state;
  state->self = bus->subscribe<uvd::frame_t>("F", [state](const uvd::frame_t&, const Received&) {});
  state.reset();
  bus.reset();  // frees the handler, whose state then drops a handle of the dying bus
  EXPECT_TRUE(watch.expired());
}

TEST(Bus, ASubscriptionMayOutliveItsBus) {
  auto bus = make_lcm_bus("memq://");
  int calls = 0;
  Subscription outliving =
      bus->subscribe<uvd::frame_t>("F", [&](const uvd::frame_t&, const Received&) { ++calls; });
  bus->publish("F", frame(1));
  bus.reset();
  outliving.reset();  // its bus is gone: nothing to unsubscribe from, nothing to touch
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace uvd::bus
