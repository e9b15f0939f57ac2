/// @file `uvd embed`: embeddings of every frame of a video or a frames folder.

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "clients/cli/commands.h"
#include "clients/cli/frame_input.h"

namespace uvd::cli {
namespace {

struct EmbedOptions {
  FrameInputOptions input;
  EncoderChoice encoder;
  std::string out_path;
  std::string json_path;
  bool quiet = false;
};

void run(const EmbedOptions& options) {
  if (!has_frame_input(options.input)) throw InputError("give --video FILE or --frames DIR");
  auto encoder = open_encoder(options.encoder);
  auto source = open_frame_input(options.input);
  const encode::EncodedFrames encoded =
      encode_input(options.input, *source, *encoder, options.quiet, 0);
  save_embeddings("--out", options.out_path, encoded, *encoder, *source);

  const auto frames = encoded.embeddings.rows();
  nlohmann::json json = {
      {"num_frames", frames},
      {"dim", encoded.embeddings.cols()},
      {"encoder", encoder_json(*encoder)},
      {"out", options.out_path},
      {"timing_ms",
       {{"load", encoded.load_ms}, {"encode", encoded.encode_ms}, {"wall", encoded.wall_ms}}},
      {"frames_per_second", frames / (encoded.wall_ms / 1000.0)}};
  json["fps"] = source->fps() ? nlohmann::json(*source->fps()) : nlohmann::json(nullptr);
  if (options.json_path == "-") {
    std::cout << json.dump(2) << "\n";
  } else if (!options.json_path.empty()) {
    std::ofstream out(options.json_path);
    if (!out) throw InputError("--json: cannot open '" + options.json_path + "' for writing");
    out << json.dump(2) << "\n";
  } else if (!options.quiet) {
    std::cout << "wrote " << options.out_path << ": " << frames << " frames x "
              << encoded.embeddings.cols() << " dims (" << encoder->name() << ", "
              << encoder->fingerprint() << ") in " << encoded.wall_ms << " ms\n";
  }
}

}  // namespace

void add_embed_command(CLI::App& app) {
  auto options = std::make_shared<EmbedOptions>();
  CLI::App* command =
      app.add_subcommand("embed", "Embed every frame of a video or frames folder to .npy");
  add_frame_input_options(command, options->input);
  add_encoder_options(command, options->encoder);
  command
      ->add_option("--out", options->out_path,
                   "Embeddings .npy (float32, frames x dims); identity in .encoder.json")
      ->required();
  command->add_option("--json", options->json_path, "Write a summary as JSON here ('-': stdout)");
  command->add_flag("--quiet", options->quiet, "No progress bar, no summary line");
  command->callback([options] { run(*options); });
}

}  // namespace uvd::cli
