/// @file Checks what headless Chromium rendered of `uvd view`'s page: the DOM it dumped and the
/// screenshot it took in the same run. For stream STREAM the page must have loaded a camera
/// frame and a subgoal thumbnail and drawn a curve of at least MIN_POINTS points (the DOM's
/// data-* attributes, which the page sets only after an image loaded or a curve was drawn), and
/// the screenshot must show them: the frame and the subgoal boxes not blank (grey standard
/// deviation), the curve box with pixels of the distance curve's colour and of the reward's.
/// Prints every figure; exits 1 naming each thing missing.
/// MIN_SHOWN (default 1) is how many frames the page must have shown one after the other while
/// it was open (data-loaded): more than one shows the view updating live.
/// Usage: view_check DOM_FILE PNG_FILE STREAM [MIN_POINTS [MIN_SHOWN]]

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "daemon/options/last_resort.h"

namespace {

using Attributes = std::map<std::string, std::string>;

// The attributes of the first <TAG ...> in `html` whose class is `cls`.
std::optional<Attributes> element(const std::string& html, const std::string& tag,
                                  const std::string& cls) {
  const std::regex tag_re("<" + tag + "\\b[^>]*>");
  const std::regex attr_re("([a-zA-Z-]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), tag_re);
       it != std::sregex_iterator(); ++it) {
    const std::string text = it->str();
    Attributes attributes;
    for (auto a = std::sregex_iterator(text.begin(), text.end(), attr_re);
         a != std::sregex_iterator(); ++a)
      attributes[(*a)[1]] = (*a)[2];
    if (attributes["class"] == cls) return attributes;
  }
  return std::nullopt;
}

int number(const Attributes& a, const std::string& name) {
  const auto it = a.find(name);
  if (it == a.end() || it->second.empty()) return -1;
  try {
    return std::stoi(it->second);
  } catch (const std::exception&) {
    return -1;
  }
}

// data-box "x,y,w,h" (CSS pixels = screenshot pixels) clipped to the screenshot.
std::optional<cv::Rect> box(const Attributes& a, const cv::Mat& image) {
  const auto it = a.find("data-box");
  if (it == a.end()) return std::nullopt;
  std::vector<int> v;
  std::stringstream in(it->second);
  for (std::string part; std::getline(in, part, ',');) v.push_back(std::atoi(part.c_str()));
  if (v.size() != 4) return std::nullopt;
  const cv::Rect r = cv::Rect(v[0], v[1], v[2], v[3]) & cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() < v[2] * v[3] / 2 || r.area() == 0) return std::nullopt;  // mostly off the shot
  return r;
}

double grey_stddev(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  cv::Scalar mean, stddev;
  cv::meanStdDev(grey, mean, stddev);
  return stddev[0];
}

// Pixels within `tolerance` (per channel) of the RGB colour.
int pixels_of(const cv::Mat& bgr, int r, int g, int b, int tolerance) {
  cv::Mat mask;
  cv::inRange(bgr, cv::Scalar(b - tolerance, g - tolerance, r - tolerance),
              cv::Scalar(b + tolerance, g + tolerance, r + tolerance), mask);
  return cv::countNonZero(mask);
}

// The program; main() adds the last-resort handler.
int run(int argc, char** argv) {
  if (argc < 4 || argc > 6) {
    std::cerr << "usage: view_check DOM_FILE PNG_FILE STREAM [MIN_POINTS [MIN_SHOWN]]\n";
    return 2;
  }
  std::ifstream in(argv[1]);
  std::stringstream text;
  text << in.rdbuf();
  const std::string dom = text.str();
  const cv::Mat shot = cv::imread(argv[2], cv::IMREAD_COLOR);
  const std::string stream = argv[3];
  const int min_points = argc > 4 ? std::atoi(argv[4]) : 10;
  const int min_shown = argc > 5 ? std::atoi(argv[5]) : 1;
  if (dom.empty()) {
    std::cerr << argv[1] << ": empty or unreadable DOM dump\n";
    return 2;
  }
  if (shot.empty()) {
    std::cerr << argv[2] << ": not a readable image\n";
    return 2;
  }
  std::cout << "screenshot " << shot.cols << "x" << shot.rows << "\n";
  std::vector<std::string> missing;

  // The stream's card: from its data-stream attribute to the next card.
  const std::string marker = "data-stream=\"" + stream + "\"";
  const auto start = dom.find(marker);
  if (start == std::string::npos) {
    std::cout << "FAIL: no card of stream " << stream << " on the page\n";
    return 1;
  }
  const auto end = dom.find("data-stream=\"", start + marker.size());
  const std::string card = dom.substr(start, end == std::string::npos ? end : end - start);

  const auto frame = element(card, "img", "frame");
  const auto subgoal = element(card, "img", "subgoal");
  const auto curve = element(card, "canvas", "curve");
  const auto strip = element(card, "div", "strip");
  const int frame_index = frame ? number(*frame, "data-frame-index") : -1;
  const int frames_shown = frame ? number(*frame, "data-loaded") : -1;
  const int subgoal_index = subgoal ? number(*subgoal, "data-subgoal-index") : -1;
  const int points = curve ? number(*curve, "data-points") : -1;
  const int thumbs = strip ? number(*strip, "data-thumbs") : -1;
  std::cout << "DOM: frame " << frame_index << " (" << frames_shown << " shown), subgoal "
            << subgoal_index << ", curve points " << points << ", subgoal thumbnails " << thumbs
            << "\n";
  if (frame_index < 0) missing.push_back("no camera frame loaded (data-frame-index)");
  if (frame_index >= 0 && frames_shown < min_shown)
    missing.push_back("the page showed " + std::to_string(frames_shown) + " frames, fewer than " +
                      std::to_string(min_shown));
  if (subgoal_index < 0) missing.push_back("no subgoal thumbnail loaded (data-subgoal-index)");
  if (points < min_points)
    missing.push_back("curve has " + std::to_string(points) + " points, fewer than " +
                      std::to_string(min_points));
  if (thumbs < 1) missing.push_back("no thumbnail in the subgoal list (data-thumbs)");

  // The screenshot: the same elements, where the DOM says they are.
  const auto shown = [&](const std::optional<Attributes>& e, const std::string& what) {
    const auto r = e ? box(*e, shot) : std::nullopt;
    if (!r) {
      missing.push_back(what + ": no box on the screenshot");
      return cv::Mat();
    }
    std::cout << what << " box " << r->x << "," << r->y << " " << r->width << "x" << r->height;
    return shot(*r);
  };
  for (const auto& [e, what] : {std::pair{frame, "frame"}, std::pair{subgoal, "subgoal"}}) {
    const cv::Mat region = shown(e, what);
    if (region.empty()) continue;
    const double sd = grey_stddev(region);
    std::cout << ": grey stddev " << sd << "\n";
    if (sd < 8) missing.push_back(std::string(what) + " box is blank on the screenshot");
  }
  const cv::Mat plot = shown(curve, "curve");
  if (!plot.empty()) {
    const int blue = pixels_of(plot, 0x1f, 0x77, 0xb4, 40);
    const int orange = pixels_of(plot, 0xff, 0x7f, 0x0e, 40);
    std::cout << ": " << blue << " distance pixels, " << orange << " reward pixels\n";
    if (blue < 50) missing.push_back("no distance curve on the screenshot");
    if (orange < 50) missing.push_back("no reward curve on the screenshot");
  }

  for (const auto& m : missing) std::cout << "FAIL: " << m << "\n";
  if (missing.empty())
    std::cout << "view_check: the page shows the frame, the subgoal and the curves\n";
  return missing.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  return uvd::options::run_main("view_check", [&] { return run(argc, argv); });
}
