/// @file make_encoder(): the encoder spec string to an encoder.

#include <dlfcn.h>
#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "daemon/encode/encoder.h"
#include "daemon/encode/onnx_encoder.h"
#include "daemon/encode/pixel_encoder.h"
#include "daemon/encode/torchscript_encoder.h"

namespace uvd::encode {
namespace {

constexpr const char* kTorchScriptPlugin = "libuvd_torchscript.so";

constexpr const char* kKitchenModel = "kitchen.pt";

// Folders relative to the program, separated by ':', then the result's file name appended.
std::vector<std::filesystem::path> next_to_program(const char* dirs_text, const char* file) {
  std::vector<std::filesystem::path> out;
  std::error_code error;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return out;
  std::istringstream dirs(dirs_text);
  for (std::string dir; std::getline(dirs, dir, ':');)
    out.push_back((program.parent_path() / dir / file).lexically_normal());
  return out;
}

// Where the TorchScript plugin may be: $UVD_PLUGIN_DIR, then the folders the build puts it in
// relative to the program's own (the build tree's lib/, the install's lib/uvd/).
std::vector<std::filesystem::path> plugin_candidates() {
  std::vector<std::filesystem::path> out;
  if (const char* dir = std::getenv("UVD_PLUGIN_DIR"); dir != nullptr && *dir != '\0')
    out.push_back(std::filesystem::path(dir) / kTorchScriptPlugin);
  for (auto& path : next_to_program(UVD_PLUGIN_DIRS_FROM_PROGRAM, kTorchScriptPlugin))
    out.push_back(std::move(path));
  return out;
}

using MakeTorchScript = Encoder* (*)(const std::string&, const EncoderOptions&);

// The plugin's factory, loaded once (libtorch's start-up is paid here, not by every program).
// Throws std::invalid_argument naming `spec` and every place tried if it cannot be loaded.
MakeTorchScript torchscript_factory(const std::string& spec) {
  static std::once_flag once;
  static MakeTorchScript factory = nullptr;
  static std::string failure;
  std::call_once(once, [] {
    std::string tried;
    for (const std::filesystem::path& candidate : plugin_candidates()) {
      void* handle = dlopen(candidate.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (handle == nullptr) {
        tried += fmt::format("\n  {}: {}", candidate.string(), dlerror());
        continue;
      }
      factory = reinterpret_cast<MakeTorchScript>(dlsym(handle, "uvd_make_torchscript_encoder"));
      if (factory != nullptr) return;
      tried += fmt::format("\n  {}: no uvd_make_torchscript_encoder", candidate.string());
    }
    failure =
        fmt::format("cannot load the TorchScript runtime {}; tried:{}", kTorchScriptPlugin, tried);
  });
  if (factory == nullptr)
    throw std::invalid_argument(fmt::format("encoder '{}': {}", spec, failure));
  return factory;
}

}  // namespace

std::string kitchen_model_path() {
  std::vector<std::filesystem::path> candidates;
  if (const char* dir = std::getenv("UVD_MODEL_DIR"); dir != nullptr && *dir != '\0')
    candidates.push_back(std::filesystem::path(dir) / kKitchenModel);
  for (auto& path : next_to_program(UVD_MODEL_DIRS_FROM_PROGRAM, kKitchenModel))
    candidates.push_back(std::move(path));
  candidates.push_back(std::filesystem::path(UVD_SOURCE_MODEL_DIR) / kKitchenModel);
  std::string tried;
  for (const std::filesystem::path& candidate : candidates) {
    std::error_code error;
    if (std::filesystem::is_regular_file(candidate, error)) return candidate.string();
    tried += "\n  " + candidate.string();
  }
  throw std::invalid_argument(
      fmt::format("encoder '{}': the shipped model {} is not in any of:{}", kKitchenEncoder,
                  kKitchenModel, tried));
}

std::unique_ptr<Encoder> make_encoder(const std::string& spec, const EncoderOptions& options) {
  if (options.batch_size < 1)
    throw std::invalid_argument(
        fmt::format("batch_size: must be >= 1, got {}", options.batch_size));
  if (options.threads < 0)
    throw std::invalid_argument(fmt::format("threads: must be >= 0, got {}", options.threads));
  if (spec == "pixel") return std::make_unique<PixelEncoder>(options.batch_size);
  if (spec == kKitchenEncoder)
    return std::unique_ptr<Encoder>(torchscript_factory(spec)(kitchen_model_path(), options));
  for (const std::string_view kind : {"onnx:", "torchscript:"}) {
    if (spec.rfind(kind, 0) != 0) continue;
    if (spec.size() == kind.size())
      throw std::invalid_argument(
          fmt::format("encoder '{}': missing the model path after '{}'", spec, kind));
    const std::string path = spec.substr(kind.size());
    if (kind == "onnx:") return std::make_unique<OnnxEncoder>(path, options);
    return std::unique_ptr<Encoder>(torchscript_factory(spec)(path, options));
  }
  throw std::invalid_argument(fmt::format(
      "encoder '{}': unknown kind; expected 'pixel', 'kitchen', 'onnx:PATH' or 'torchscript:PATH'",
      spec));
}

}  // namespace uvd::encode
