#pragma once
/// @file Helpers of the ONNX and TorchScript encoder tests: the model the ctest fixture exported
/// (path in an environment variable), its sidecar, and copies of it with other sidecars.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "daemon/encode/sidecar.h"

namespace uvd::encode::testing {

/// The exported model named by environment variable `variable` (set by ctest).
inline std::string exported_model(const char* variable) {
  const char* path = std::getenv(variable);
  if (path == nullptr) ADD_FAILURE() << variable << " is not set (run through ctest)";
  return path ? path : "";
}

/// The model's sidecar as JSON.
inline nlohmann::json sidecar_of(const std::string& model) {
  std::ifstream in(sidecar_path(model));
  return nlohmann::json::parse(in);
}

/// `model` in a folder of its own under `name`, with `sidecar_text` as its sidecar (a symlink
/// to the model: no copy of hundreds of MB). The link is made anew each time: one left in the
/// temporary directory by another checkout points at another export of the model, whose bytes
/// differ (TorchScript archives record the exporting script's path).
inline std::string model_with_sidecar(const std::string& model, const std::string& name,
                                      const std::string& sidecar_text) {
  const std::filesystem::path source(model);
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("uvd_" + name);
  std::filesystem::create_directories(dir);
  const std::filesystem::path copy = dir / ("model" + source.extension().string());
  std::filesystem::remove(copy);
  std::filesystem::create_symlink(source, copy);
  std::ofstream(dir / "model.json") << sidecar_text;
  return copy.string();
}

/// The message of the std::invalid_argument that loading `path` as EncoderT throws ("" if none).
template <typename EncoderT>
std::string load_error(const std::string& path) {
  try {
    EncoderT encoder(path, {});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace uvd::encode::testing
