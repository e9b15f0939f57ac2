/// @file Bus: fault reporting shared by every transport.

#include "daemon/bus/bus.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>

namespace uvd::bus {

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

std::int64_t now_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace uvd::bus
