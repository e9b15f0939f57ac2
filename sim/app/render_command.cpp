/// @file `uvd-sim render`: one frame of a seeded initial state (or after an expert run).

#include <filesystem>
#include <iostream>
#include <memory>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "sim/app/commands.h"
#include "sim/app/sim_options.h"
#include "sim/kitchen_env.h"
#include "sim/renderer.h"

namespace uvd::sim {
namespace {

const std::vector<std::string> kOptions = {"seed", "width", "height", "out"};

/// Where --out puts the image: the file named, or kitchen_seed<SEED>.png in a folder (one that
/// exists, or a name ending in '/', created). Throws std::invalid_argument for a file name
/// OpenCV has no writer for (it would fail with its own error after the rendering).
std::string output_file(const SimConfig& config) {
  namespace fs = std::filesystem;
  if (config.out.empty())
    throw std::invalid_argument("--out: required (a .png or .jpg file, or a folder)");
  std::error_code ec;
  if (config.out.back() == '/' || fs::is_directory(config.out, ec)) {
    fs::create_directories(config.out, ec);
    if (ec)
      throw std::invalid_argument("--out: cannot create folder '" + config.out +
                                  "': " + ec.message());
    return (fs::path(config.out) / ("kitchen_seed" + std::to_string(config.seed) + ".png"))
        .string();
  }
  if (!cv::haveImageWriter(config.out))
    throw std::invalid_argument("--out: '" + config.out +
                                "' is not an image file name (give a .png or .jpg file, or a "
                                "folder)");
  return config.out;
}

void run(const SimConfig& config) {
  const std::string file = output_file(config);
  KitchenEnv env;
  env.reset(config.seed);
  Renderer renderer(env.model(), config.width, config.height);
  cv::Mat bgr;
  cv::cvtColor(renderer.render(env.model(), env.data()), bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(file, bgr)) throw std::invalid_argument("--out: cannot write '" + file + "'");
  std::cout << "wrote " << file << " (" << config.width << "x" << config.height << ", "
            << renderer.gl_renderer() << ")\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  add_sim_command(app, "render", "Render the seeded initial state to a PNG (a file, or a folder)",
                  kOptions, run);
}

}  // namespace uvd::sim
