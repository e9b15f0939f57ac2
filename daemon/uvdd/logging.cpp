/// @file spdlog set-up.

#include "daemon/uvdd/logging.h"

#include <spdlog/pattern_formatter.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <string_view>

#include "proto_lcm/ids.h"

namespace uvd::uvdd {
namespace {

class EscapingFormatter final : public spdlog::formatter {
 public:
  explicit EscapingFormatter(std::unique_ptr<spdlog::formatter> inner) : inner_(std::move(inner)) {}

  void format(const spdlog::details::log_msg& msg, spdlog::memory_buf_t& dest) override {
    const std::string payload =
        proto::escape_unprintable(std::string_view(msg.payload.data(), msg.payload.size()));
    spdlog::details::log_msg escaped = msg;
    escaped.payload = payload;
    inner_->format(escaped, dest);
    // The colour range of the level, which the colour sinks read from the message they passed.
    msg.color_range_start = escaped.color_range_start;
    msg.color_range_end = escaped.color_range_end;
  }
  std::unique_ptr<spdlog::formatter> clone() const override {
    return std::make_unique<EscapingFormatter>(inner_->clone());
  }

 private:
  std::unique_ptr<spdlog::formatter> inner_;
};

}  // namespace

std::unique_ptr<spdlog::formatter> log_formatter(const std::string& pattern) {
  return std::make_unique<EscapingFormatter>(std::make_unique<spdlog::pattern_formatter>(pattern));
}

void setup_logging(const std::string& level) {
  auto logger = spdlog::stderr_color_mt("uvdd");
  spdlog::set_default_logger(logger);
  spdlog::set_level(spdlog::level::from_str(level));
  spdlog::set_formatter(log_formatter());
  spdlog::flush_on(spdlog::level::info);
}

}  // namespace uvd::uvdd
