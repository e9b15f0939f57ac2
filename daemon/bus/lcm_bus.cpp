/// @file The LCM implementation of Bus.

#include <cerrno>
#include <chrono>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <list>
#include <mutex>
#include <stdexcept>

#include "daemon/bus/bus.h"

namespace uvd::bus {
namespace {

class LcmBus;

// One subscription; LCM calls its member function from inside handle().
struct LcmSubscription {
  LcmBus* bus;
  std::function<void(const std::uint8_t*, std::size_t, const Received&)> handler;

  void on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel);
};

class LcmBus final : public Bus {
 public:
  explicit LcmBus(const std::string& url) : lcm_(url) {
    if (!lcm_.good()) throw std::runtime_error("lcm: cannot start with url '" + url + "'");
  }

  int handle(int timeout_ms) override {
    int handled = 0;
    // Wait for the first message, then drain whatever else is already queued.
    for (int wait = timeout_ms;; wait = 0) {
      const int status = lcm_.handleTimeout(wait);
      if (status < 0 && errno == EINTR) return handled;  // a signal: let the caller look
      if (status < 0)
        throw std::runtime_error(std::string("lcm: handle failed: ") + std::strerror(errno));
      if (status == 0) return handled;
      ++handled;
    }
  }

  void deliver(const BytesHandler& handler, const lcm::ReceiveBuffer* buffer,
               const std::string& channel) noexcept {
    Received where;
    try {
      where.channel = channel;
    } catch (...) {
      return;
    }
    where.recv_utime = buffer->recv_utime;
    where.recv_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                        std::chrono::steady_clock::now().time_since_epoch())
                        .count();
    dispatch(handler, static_cast<const std::uint8_t*>(buffer->data),
             static_cast<std::size_t>(buffer->data_size), where);
  }

 protected:
  void publish_bytes(const std::string& channel, const std::uint8_t* data,
                     std::size_t size) override {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    if (lcm_.publish(channel, data, static_cast<unsigned int>(size)) != 0)
      throw std::runtime_error("lcm: publish on " + channel + " failed");
  }

  void subscribe_bytes(const std::string& channel, BytesHandler handler,
                       int queue_capacity) override {
    subscriptions_.push_back(LcmSubscription{this, std::move(handler)});
    lcm::Subscription* subscription =
        lcm_.subscribe(channel, &LcmSubscription::on_message, &subscriptions_.back());
    if (subscription == nullptr) throw std::runtime_error("lcm: cannot subscribe to " + channel);
    subscription->setQueueCapacity(queue_capacity);
  }

 private:
  lcm::LCM lcm_;
  std::mutex publish_mutex_;
  std::list<LcmSubscription> subscriptions_;  // stable addresses for LCM's callbacks
};

void LcmSubscription::on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
  bus->deliver(handler, buffer, channel);
}

}  // namespace

std::unique_ptr<Bus> make_lcm_bus(const std::string& url) { return std::make_unique<LcmBus>(url); }

}  // namespace uvd::bus
