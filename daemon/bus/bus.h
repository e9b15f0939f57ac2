#pragma once
/// @file A small message bus with typed publish/subscribe; hides the transport (LCM).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

// An installed header: it includes the others by their public names (clients/lib/CMakeLists.txt).
#include "uvd/proto/wire_check.h"

namespace uvd::bus {

/// Where and when a message arrived.
struct Received {
  std::string channel;      ///< Channel it arrived on.
  std::int64_t recv_utime;  ///< Receive time, microseconds since the epoch (system clock).
  std::int64_t recv_ns;     ///< Receive time on the steady clock, nanoseconds (for latencies).
};

class Bus;

/// What subscribe() returns: the registration stays while this handle lives. Destroying the
/// handle (or reset(), or moving another handle over it) unsubscribes: the handler is never
/// called again and is freed. A handle may be dropped inside any handler, including its own,
/// and may outlive its bus (dropping it then does nothing). Drop it on the thread that calls
/// the bus's handle(), as with subscribe().
class [[nodiscard]] Subscription {
 public:
  /// A handle that holds nothing.
  Subscription() = default;
  Subscription(Subscription&& other) noexcept;
  Subscription& operator=(Subscription&& other) noexcept;
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;
  ~Subscription() { reset(); }

  /// Unsubscribes now; does nothing if the handle holds nothing or its bus is gone.
  void reset() noexcept;

 private:
  friend class Bus;
  Subscription(std::weak_ptr<Bus*> bus, std::uint64_t id) : bus_(std::move(bus)), id_(id) {}

  std::weak_ptr<Bus*> bus_;  // expires when the bus is destroyed
  std::uint64_t id_ = 0;     // the transport's id of the registration
};

/// Reports a message that could not be decoded or a handler that threw. Never throws itself.
using FaultHandler = std::function<void(const Received& where, const std::string& what)>;

/// Typed publish/subscribe over some transport. Handlers run inside handle(), on the caller's
/// thread; publish() may be called from any thread, subscribe() and dropping a Subscription
/// only on the thread that calls handle(). An exception thrown by a handler and an
/// undecodable message are caught and reported to the fault handler, never propagated.
class Bus {
 public:
  Bus() = default;
  Bus(const Bus&) = delete;
  Bus& operator=(const Bus&) = delete;
  virtual ~Bus() = default;

  /// Encodes `message` (an lcm-gen type) and sends it on `channel`.
  template <typename Message>
  void publish(const std::string& channel, const Message& message) {
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(message.getEncodedSize()));
    message.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
    publish_bytes(channel, bytes.data(), bytes.size());
  }

  /// Calls `handler` with every `Message` arriving on `channel` (exact name, no pattern) until
  /// the returned handle is dropped. At most `queue_capacity` messages wait for handle(); the
  /// transport drops newer ones beyond that. The bytes are checked first by the type's wire
  /// check (proto::WireCheckOf, every declared count against the bytes that follow, as decode()
  /// allocates what they declare): bytes it finds a problem with are reported as a fault,
  /// naming the field, and never decoded.
  template <typename Message>
  Subscription subscribe(const std::string& channel,
                         std::function<void(const Message&, const Received&)> handler,
                         int queue_capacity = 30) {
    const std::uint64_t id = subscribe_bytes(
        channel,
        [this, handler = std::move(handler)](const std::uint8_t* data, std::size_t size,
                                             const Received& where) {
          if (std::optional<std::string> problem =
                  proto::WireCheckOf<Message>::problem(data, size)) {
            report_fault(
                where, "cannot decode a " + std::string(Message::getTypeName()) + ": " + *problem);
            return;
          }
          Message message;
          if (message.decode(data, 0, static_cast<int>(size)) < 0) {
            report_fault(where, "cannot decode a " + std::string(Message::getTypeName()) +
                                    " (wrong type or fingerprint, or truncated)");
            return;
          }
          handler(message, where);
        },
        queue_capacity);
    return Subscription(self_, id);
  }

  /// Member-function form of subscribe(); `object` must outlive the returned handle.
  template <typename Message, typename Object>
  Subscription subscribe(const std::string& channel,
                         void (Object::*method)(const Message&, const Received&), Object* object,
                         int queue_capacity = 30) {
    return subscribe<Message>(
        channel, [object, method](const Message& m, const Received& r) { (object->*method)(m, r); },
        queue_capacity);
  }

  /// Dispatches waiting messages to handlers, waiting up to `timeout_ms` for the first one.
  /// Returns the number of messages handled (0 on timeout); throws std::runtime_error if the
  /// transport failed.
  virtual int handle(int timeout_ms) = 0;

  /// Replaces the fault handler (the default logs through spdlog).
  void set_fault_handler(FaultHandler handler) { fault_handler_ = std::move(handler); }

 protected:
  /// Raw handler for one channel; runs inside handle().
  using BytesHandler =
      std::function<void(const std::uint8_t* data, std::size_t size, const Received& where)>;

  /// Sends bytes on a channel; thread-safe.
  virtual void publish_bytes(const std::string& channel, const std::uint8_t* data,
                             std::size_t size) = 0;
  /// Registers a raw handler for exactly `channel`; returns its id for unsubscribe_bytes().
  virtual std::uint64_t subscribe_bytes(const std::string& channel, BytesHandler handler,
                                        int queue_capacity) = 0;
  /// Removes the handler registered as `id` (ignores unknown ids) so it is never called again,
  /// and frees it. Must be safe inside a handler, including the one removed.
  virtual void unsubscribe_bytes(std::uint64_t id) noexcept = 0;
  /// Turns every outstanding Subscription into a no-op; a transport's destructor calls it
  /// first, before its handlers are destroyed.
  void detach_subscriptions() noexcept { self_.reset(); }
  /// Runs `handler`, turning any exception into a fault report.
  void dispatch(const BytesHandler& handler, const std::uint8_t* data, std::size_t size,
                const Received& where) noexcept;
  /// Forwards to the fault handler, swallowing anything it throws.
  void report_fault(const Received& where, const std::string& what) noexcept;

 private:
  friend class Subscription;  // calls unsubscribe_bytes()

  FaultHandler fault_handler_;
  std::shared_ptr<Bus*> self_ = std::make_shared<Bus*>(this);  // Subscriptions watch it
};

/// A bus over LCM. `url` as for lcm_create, e.g. "udpm://239.255.76.67:7667?ttl=0" or
/// "memq://" (in-process, for tests). Throws std::runtime_error if LCM cannot start.
std::unique_ptr<Bus> make_lcm_bus(const std::string& url);

/// Current time in microseconds since the epoch (the utime of every message).
std::int64_t now_utime();

/// Current steady-clock time in nanoseconds (Received::recv_ns; for latencies and timeouts).
std::int64_t steady_ns();

/// Milliseconds of steady clock since `start_ns` (a steady_ns() value).
double ms_since(std::int64_t start_ns);

/// Seconds of steady clock since `start_ns` (a steady_ns() value).
double seconds_since(std::int64_t start_ns);

}  // namespace uvd::bus
