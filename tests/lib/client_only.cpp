/// @file A program that links the client library and nothing else: it sends one JPEG frame on
/// memq:// and checks it arrives decodable. check_client_links.sh runs it and inspects what it
/// loads (no OpenCV dnn, no OpenSSL: robot stacks get LCM, OpenCV imgcodecs and little else).

#include <cstdio>
#include <memory>
#include <opencv2/core.hpp>

#include "clients/lib/uvd_client.h"
#include "daemon/bus/bus.h"
#include "proto_lcm/image_codec.h"

int main() {
  auto bus = uvd::bus::make_lcm_bus("memq://");
  uvd::client::Client client(*bus);
  int decoded = 0;
  const uvd::bus::Subscription frames = bus->subscribe<uvd::frame_t>(
      client.channels().frame,
      [&decoded](const uvd::frame_t& frame, const uvd::bus::Received&) {
        decoded += uvd::proto::decode(frame.image).size() == cv::Size(16, 8);
      },
      10);
  client.send_frame("cam0", "ep", 0, uvd::client::Role::kLive,
                    cv::Mat(8, 16, CV_8UC3, cv::Scalar(10, 20, 30)));
  client.handle(1000);
  if (decoded != 1) {
    std::fprintf(stderr, "client_only: the frame did not come back decodable\n");
    return 1;
  }
  return 0;
}
