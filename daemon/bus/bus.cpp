/// @file Bus: subscription handles and fault reporting shared by every transport.

#include "daemon/bus/bus.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>
#include <utility>

namespace uvd::bus {

Subscription::Subscription(Subscription&& other) noexcept
    : bus_(std::move(other.bus_)), id_(std::exchange(other.id_, 0)) {}

Subscription& Subscription::operator=(Subscription&& other) noexcept {
  Subscription taken(std::move(other));
  std::swap(bus_, taken.bus_);
  std::swap(id_, taken.id_);
  return *this;  // `taken` now holds the old registration and drops it
}

void Subscription::reset() noexcept {
  // Empty this handle before unsubscribing: freeing the handler may destroy this very handle
  // (when the handler's state owns it), so nothing below may touch a member.
  const std::shared_ptr<Bus*> bus = std::exchange(bus_, {}).lock();
  const std::uint64_t id = std::exchange(id_, 0);
  if (bus) (*bus)->unsubscribe_bytes(id);
}

void Bus::dispatch(const BytesHandler& handler, const std::uint8_t* data, std::size_t size,
                   const Received& where) noexcept {
  try {
    handler(data, size, where);
  } catch (const std::exception& e) {
    report_fault(where, std::string("handler failed: ") + e.what());
  } catch (...) {
    report_fault(where, "handler failed with a non-standard exception");
  }
}

void Bus::report_fault(const Received& where, const std::string& what) noexcept {
  try {
    if (fault_handler_) {
      fault_handler_(where, what);
    } else {
      spdlog::warn("bus: channel {}: {}", where.channel, what);
    }
  } catch (...) {
    // A failing fault handler must not take the transport down.
  }
}

std::int64_t steady_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

double ms_since(std::int64_t start_ns) { return static_cast<double>(steady_ns() - start_ns) / 1e6; }

double seconds_since(std::int64_t start_ns) {
  return static_cast<double>(steady_ns() - start_ns) / 1e9;
}

std::int64_t now_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace uvd::bus
