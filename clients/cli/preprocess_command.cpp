/// @file `uvd preprocess`: the exact network inputs a preset makes (and the preset table).

#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "clients/cli/commands.h"
#include "clients/cli/frame_input.h"
#include "daemon/encode/preset.h"
#include "daemon/io/npy.h"

namespace uvd::cli {
namespace {

struct PreprocessOptions {
  FrameInputOptions input;
  std::string preset;
  std::string out_path;
  bool list = false;
};

encode::Preset parse_preset(const std::string& text) {
  try {
    if (!text.empty() && text.front() == '{')
      return encode::preset_from_json(nlohmann::json::parse(text));
    return encode::preset_by_name(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(std::string("--preset: not valid JSON: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--preset: ") + e.what());
  }
}

void run(const PreprocessOptions& options) {
  if (options.list) {
    nlohmann::json table = nlohmann::json::array();
    for (const auto& preset : encode::builtin_presets())
      table.push_back(encode::preset_to_json(preset));
    std::cout << table.dump(2) << "\n";
    return;
  }
  if (options.preset.empty()) throw InputError("--preset is required (or --list-presets)");
  if (options.out_path.empty()) throw InputError("--out is required");
  if (!has_frame_input(options.input)) throw InputError("give --video FILE or --frames DIR");
  const encode::Preset preset = parse_preset(options.preset);
  auto source = open_frame_input(options.input);
  std::vector<float> data;
  std::size_t frames = 0;
  try {
    while (auto frame = source->next()) {
      const cv::Mat blob = encode::preprocess(frame->rgb, preset);
      data.insert(data.end(), blob.ptr<float>(), blob.ptr<float>() + blob.total());
      ++frames;
    }
  } catch (const proto::DecodeError& e) {
    throw InputError(std::string(options.input.video.empty() ? "--frames: " : "--video: ") +
                     e.what());
  }
  const auto s = static_cast<std::size_t>(preset.input_size);
  try {
    io::write_npy(options.out_path, data.data(), {frames, 3, s, s});
  } catch (const io::NpyError& e) {
    throw InputError(std::string("--out: ") + e.what());
  }
}

}  // namespace

void add_preprocess_command(CLI::App& app) {
  auto options = std::make_shared<PreprocessOptions>();
  CLI::App* command = app.add_subcommand(
      "preprocess", "Write the network inputs a preset makes from frames (N x 3 x S x S .npy)");
  add_frame_input_options(command, options->input);
  command->add_option("--preset", options->preset,
                      "Built-in preset name, or a JSON object {\"base\": NAME, field: value}");
  command->add_option("--out", options->out_path, "Output .npy (float32, N x 3 x S x S)");
  command->add_flag("--list-presets", options->list, "Print the built-in presets as JSON");
  command->callback([options] { run(*options); });
}

}  // namespace uvd::cli
