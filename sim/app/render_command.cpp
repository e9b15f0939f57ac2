/// @file `uvd-sim render`: one frame of a seeded initial state (or after an expert run).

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

void run(const SimConfig& config) {
  if (config.out.empty()) throw std::invalid_argument("--out: required (a .png file)");
  KitchenEnv env;
  env.reset(config.seed);
  Renderer renderer(env.model(), config.width, config.height);
  cv::Mat bgr;
  cv::cvtColor(renderer.render(env.model(), env.data()), bgr, cv::COLOR_RGB2BGR);
  if (!cv::imwrite(config.out, bgr)) {
    throw std::invalid_argument("--out: cannot write '" + config.out + "'");
  }
  std::cout << "wrote " << config.out << " (" << config.width << "x" << config.height << ", "
            << renderer.gl_renderer() << ")\n";
}

}  // namespace

void add_render_command(CLI::App& app) {
  add_sim_command(app, "render", "Render the seeded initial state to a PNG", kOptions, run);
}

}  // namespace uvd::sim
