/// @file lcm_log_tool: the two ends of decompose_lcm_log_test.sh.
///   lcm_log_tool bot-core OUT.lcm VIDEO STREAM CHANNEL EPISODE
///     writes an LCM log (lcm::LogFile) a robot stack's MJPEG camera would give: BEGIN_DEMO
///     EPISODE for STREAM, every frame of VIDEO as bot_core.image_t on CHANNEL (event times
///     1/30 s apart, for lcm-logplayer), END_DEMO.
///   lcm_log_tool final-subgoals LOG STREAM [PREFIX]
///     prints uvdd's final subgoal list of STREAM in LOG as JSON {"episode", "subgoals",
///     "subgoal_frames"}; exits 1 if there is none.

#include <cstdio>
#include <cstring>
#include <lcm/lcm-cpp.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <string>
#include <vector>

#include "bot_core/image_t.hpp"
#include "proto_lcm/channels.h"
#include "proto_lcm/paging.h"
#include "uvd/control_t.hpp"
#include "uvd/subgoals_t.hpp"

namespace {

constexpr std::int64_t kStartUtime = 1'700'000'000'000'000;
constexpr std::int64_t kFrameUs = 33'333;

template <typename Message>
void write(lcm::LogFile& log, const std::string& channel, std::int64_t utime, const Message& m) {
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  lcm::LogEvent event{};
  event.timestamp = utime;
  event.channel = channel;
  event.datalen = static_cast<std::int32_t>(bytes.size());
  event.data = bytes.data();
  log.writeEvent(&event);
}

uvd::control_t control(const std::string& stream, std::int8_t command, const std::string& ep) {
  uvd::control_t c{};
  c.stream = stream;
  c.command = command;
  c.episode = ep;
  c.num_frames = -1;
  return c;
}

int write_bot_core_log(char** argv) {
  const std::string stream = argv[4];
  const std::string channel = argv[5];
  const std::string episode = argv[6];
  const uvd::proto::Channels channels;
  lcm::LogFile log(argv[2], "w");
  cv::VideoCapture video(argv[3], cv::CAP_FFMPEG);
  if (!log.good() || !video.isOpened()) {
    std::fprintf(stderr, "lcm_log_tool: cannot write %s or read %s\n", argv[2], argv[3]);
    return 2;
  }
  std::int64_t t = kStartUtime;
  write(log, channels.control, t, control(stream, uvd::control_t::COMMAND_BEGIN_DEMO, episode));
  int frames = 0;
  for (cv::Mat bgr; video.read(bgr) && !bgr.empty(); ++frames) {
    std::vector<std::uint8_t> jpeg;
    cv::imencode(".jpg", bgr, jpeg);
    bot_core::image_t image{};
    t += kFrameUs;
    image.utime = t;
    image.width = bgr.cols;
    image.height = bgr.rows;
    image.pixelformat = bot_core::image_t::PIXEL_FORMAT_MJPEG;
    image.size = static_cast<std::int32_t>(jpeg.size());
    image.data = std::move(jpeg);
    write(log, channel, t, image);
  }
  write(log, channels.control, t + kFrameUs,
        control(stream, uvd::control_t::COMMAND_END_DEMO, episode));
  std::printf("wrote %d bot_core.image_t frames on %s\n", frames, channel.c_str());
  return frames > 0 ? 0 : 1;
}

std::string ints(const std::vector<std::int32_t>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i)
    out += (i ? ", " : "") + std::to_string(values[i]);
  return out + "]";
}

int final_subgoals(int argc, char** argv) {
  const std::string stream = argv[3];
  const uvd::proto::Channels channels(argc > 4 ? argv[4] : uvd::proto::kDefaultPrefix);
  lcm::LogFile log(argv[2], "r");
  if (!log.good()) return 2;
  uvd::proto::SubgoalPages pages;
  while (const lcm::LogEvent* event = log.readNextEvent()) {
    if (event->channel != channels.subgoals) continue;
    uvd::subgoals_t page;
    if (page.decode(event->data, 0, event->datalen) != event->datalen) continue;
    const auto list = pages.add(page);
    if (!list || !list->is_final || list->stream != stream) continue;
    std::printf("{\"episode\": \"%s\", \"subgoals\": %s, \"subgoal_frames\": %s}\n",
                list->episode.c_str(), ints(list->subgoals).c_str(),
                ints(list->subgoal_frames).c_str());
    return 0;
  }
  std::fprintf(stderr, "lcm_log_tool: no final subgoal list of stream %s in %s\n", stream.c_str(),
               argv[2]);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 7 && std::strcmp(argv[1], "bot-core") == 0) return write_bot_core_log(argv);
  if ((argc == 4 || argc == 5) && std::strcmp(argv[1], "final-subgoals") == 0)
    return final_subgoals(argc, argv);
  std::fprintf(stderr,
               "usage: lcm_log_tool bot-core OUT.lcm VIDEO STREAM CHANNEL EPISODE\n"
               "       lcm_log_tool final-subgoals LOG STREAM [PREFIX]\n");
  return 2;
}
