/// @file Reading the ONNX encoder sidecar.

#include "daemon/encode/sidecar.h"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace uvd::encode {

std::string sidecar_path(const std::string& model_path) {
  return std::filesystem::path(model_path).replace_extension(".json").string();
}

Sidecar read_sidecar(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("sidecar {}: cannot open file", path));
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(fmt::format("sidecar {}: not valid JSON ({})", path, e.what()));
  }
  try {
    if (!json.is_object()) throw std::invalid_argument("expected a JSON object");
    for (const char* required : {"preset", "input_size", "output", "dim"})
      if (!json.contains(required))
        throw std::invalid_argument(fmt::format("{}: missing", required));
    Sidecar s;
    s.preset = preset_from_json(json.at("preset"));
    if (!json.at("input_size").is_number_integer())
      throw std::invalid_argument("input_size: expected an integer");
    s.input_size = json.at("input_size").get<int>();
    if (s.input_size != s.preset.input_size)
      throw std::invalid_argument(fmt::format("input_size: {} but preset '{}' makes {}",
                                              s.input_size, s.preset.name, s.preset.input_size));
    if (!json.at("output").is_string() || json.at("output").get<std::string>().empty())
      throw std::invalid_argument("output: expected a non-empty string");
    s.output = json.at("output").get<std::string>();
    if (!json.at("dim").is_number_integer() || json.at("dim").get<int>() < 1)
      throw std::invalid_argument("dim: expected a positive integer");
    s.dim = json.at("dim").get<int>();
    if (json.contains("input")) {
      if (!json.at("input").is_string()) throw std::invalid_argument("input: expected a string");
      s.input = json.at("input").get<std::string>();
    }
    if (json.contains("architecture") && json.at("architecture").is_string())
      s.architecture = json.at("architecture").get<std::string>();
    return s;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("sidecar {}: {}", path, e.what()));
  }
}

}  // namespace uvd::encode
