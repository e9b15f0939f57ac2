#pragma once
/// @file Preprocessing presets: every setting that turns a decoded frame into a network input.

#include <array>
#include <nlohmann/json_fwd.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "daemon/encode/resize.h"

namespace uvd::encode {

/// How the frame is brought to the network's square input.
enum class ResizeMode {
  kShorterSideCrop,  ///< torchvision Resize(resize_size) then CenterCrop(input_size).
  kSquash,           ///< Resize to input_size x input_size, ignoring the aspect ratio.
};

/// One preprocessing recipe. Applied in this order: uint8 RGB -> float, resize (antialiased,
/// like torchvision Resize(antialias=True)), centre crop, channel order, x * scale, then
/// (x - mean[c]) / std[c]. mean/std are given in RGB order.
struct Preset {
  std::string name;                                  ///< Table key, e.g. "vip".
  ResizeMode resize = ResizeMode::kShorterSideCrop;  ///< Resize strategy.
  int resize_size = 256;                             ///< Shorter side after Resize (crop mode).
  int input_size = 224;                              ///< Network input side (after the crop).
  Interpolation interpolation = Interpolation::kBilinear;  ///< Resampling kernel.
  bool bgr = false;                                        ///< Feed B,G,R instead of R,G,B.
  float scale = 1.0f / 255.0f;                             ///< Multiplies the 0..255 values.
  std::array<float, 3> mean{0.0f, 0.0f, 0.0f};  ///< Subtracted after scaling (RGB order).
  std::array<float, 3> std{1.0f, 1.0f, 1.0f};   ///< Divides after the mean (RGB order).
  std::string source;                           ///< Where these settings come from.
};

/// The built-in presets (ResNets: vip, r3m, liv, clip-rn50, resnet50; ViTs: dinov2, dinov2-native,
/// vc1, vc1-native, clip-vit, vit-b16) and their "-squash" variants.
const std::vector<Preset>& builtin_presets();

/// A built-in preset by name. Throws std::invalid_argument listing the known names.
const Preset& preset_by_name(std::string_view name);

/// A preset from JSON: a built-in name, or an object {"base": NAME, field: value...} where
/// fields override the base (or the defaults above without a base). Throws
/// std::invalid_argument naming the field and the reason.
Preset preset_from_json(const nlohmann::json& json);

/// Every field of a preset as a JSON object (preset_from_json reads it back).
nlohmann::json preset_to_json(const Preset& preset);

/// The preprocessing numbers of a preset as a string (not its name or source), so that equal
/// recipes hash equal in an encoder's fingerprint.
std::string preset_identity(const Preset& preset);

/// Throws std::invalid_argument naming the field if a preset is out of bounds.
void validate(const Preset& preset);

/// The network input for one RGB uint8 frame: a continuous 1 x 3 x S x S CV_32F blob.
/// Throws std::invalid_argument for an empty or non-CV_8UC3 image.
cv::Mat preprocess(const cv::Mat& rgb, const Preset& preset);

}  // namespace uvd::encode
