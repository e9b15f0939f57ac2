#pragma once
/// @file The JSON sidecar that describes an ONNX encoder: preset, input size, output, dimension.

#include <string>

#include "daemon/encode/preset.h"

namespace uvd::encode {

/// Contents of `<model>.json`, written by deploy/export_encoder.py or by hand.
///
/// Example: {"preset": "vip", "input_size": 224, "output": "embedding", "dim": 1024}
/// "preset" is a built-in name or an object (see preset_from_json); "input" optionally names
/// the graph input; "architecture" is informational.
struct Sidecar {
  Preset preset;             ///< Preprocessing.
  int input_size = 0;        ///< Network input side; must equal preset.input_size.
  std::string input;         ///< Graph input name ("" = the first input).
  std::string output;        ///< Graph output to read the embedding from.
  int dim = 0;               ///< Embedding dimension the output must have.
  std::string architecture;  ///< Informational, e.g. "resnet50+fc1024".
};

/// The sidecar path of a model: the same path with the extension replaced by ".json".
std::string sidecar_path(const std::string& model_path);

/// Reads and validates a sidecar. Throws std::invalid_argument naming the file, the field and
/// the reason.
Sidecar read_sidecar(const std::string& path);

}  // namespace uvd::encode
