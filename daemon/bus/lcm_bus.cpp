/// @file The LCM implementation of Bus.

#include <cerrno>
#include <chrono>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string_view>

#include "daemon/bus/bus.h"

namespace uvd::bus {
namespace {

// LCM takes a channel as a regular expression (POSIX extended, or PCRE when built with GRegex,
// anchored at both ends); this one matches `channel` and nothing else.
std::string exact_channel_pattern(const std::string& channel) {
  constexpr std::string_view kMetacharacters = ".[\\()*+?{|^$";  // the same set in both syntaxes
  std::string pattern;
  pattern.reserve(2 * channel.size());
  for (const char c : channel) {
    if (kMetacharacters.find(c) != std::string_view::npos) pattern += '\\';
    pattern += c;
  }
  return pattern;
}

class LcmBus final : public Bus {
 public:
  explicit LcmBus(const std::string& url) : lcm_(url) {
    if (!lcm_.good()) throw std::runtime_error("lcm: cannot start with url '" + url + "'");
  }
  ~LcmBus() override { detach_subscriptions(); }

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

 protected:
  void publish_bytes(const std::string& channel, const std::uint8_t* data,
                     std::size_t size) override {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    if (lcm_.publish(channel, data, static_cast<unsigned int>(size)) != 0)
      throw std::runtime_error("lcm: publish on " + channel + " failed");
  }

  std::uint64_t subscribe_bytes(const std::string& channel, BytesHandler handler,
                                int queue_capacity) override {
    auto registration = std::make_shared<Registration>(*this, std::move(handler));
    const std::uint64_t id = next_id_++;
    // Stored before LCM holds a pointer to it, so a failure below leaves nothing dangling.
    registrations_.emplace(id, registration);
    try {
      registration->lcm_subscription = lcm_.subscribe(
          exact_channel_pattern(channel), &Registration::on_message, registration.get());
    } catch (...) {
      registrations_.erase(id);
      throw;
    }
    if (registration->lcm_subscription == nullptr) {
      registrations_.erase(id);
      throw std::runtime_error("lcm: cannot subscribe to " + channel);
    }
    registration->lcm_subscription->setQueueCapacity(queue_capacity);
    return id;
  }

  void unsubscribe_bytes(std::uint64_t id) noexcept override {
    const auto it = registrations_.find(id);
    if (it == registrations_.end()) return;
    // Freed on return (inside its own handler: when the handler returns), once the map and LCM
    // are consistent again, because destroying the handler may drop other handles.
    const std::shared_ptr<Registration> registration = std::move(it->second);
    registrations_.erase(it);
    lcm_.unsubscribe(registration->lcm_subscription);
  }

 private:
  // One subscribe_bytes(); LCM calls on_message from inside handle().
  class Registration : public std::enable_shared_from_this<Registration> {
   public:
    Registration(LcmBus& bus, BytesHandler handler) : bus_(bus), handler_(std::move(handler)) {}

    void on_message(const lcm::ReceiveBuffer* buffer, const std::string& channel) {
      // The handler may drop its own Subscription, which releases this registration: keep it,
      // and so the running handler, alive until the handler returns.
      const std::shared_ptr<Registration> self = shared_from_this();
      bus_.deliver(handler_, buffer, channel);
    }

    lcm::Subscription* lcm_subscription = nullptr;  // LCM's side, for unsubscribing

   private:
    LcmBus& bus_;
    BytesHandler handler_;
  };

  void deliver(const BytesHandler& handler, const lcm::ReceiveBuffer* buffer,
               const std::string& channel) noexcept {
    Received where;
    try {
      where.channel = channel;
    } catch (...) {
      return;
    }
    where.recv_utime = buffer->recv_utime;
    where.recv_ns = steady_ns();
    dispatch(handler, static_cast<const std::uint8_t*>(buffer->data),
             static_cast<std::size_t>(buffer->data_size), where);
  }

  lcm::LCM lcm_;
  std::mutex publish_mutex_;
  std::map<std::uint64_t, std::shared_ptr<Registration>> registrations_;  // by id
  std::uint64_t next_id_ = 1;
};

}  // namespace

std::unique_ptr<Bus> make_lcm_bus(const std::string& url) { return std::make_unique<LcmBus>(url); }

}  // namespace uvd::bus
