/// @file The preset table and the preprocessing it drives.

#include "daemon/encode/preset.h"

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

namespace uvd::encode {
namespace {

constexpr std::array<float, 3> kImagenetMean{0.485f, 0.456f, 0.406f};
constexpr std::array<float, 3> kImagenetStd{0.229f, 0.224f, 0.225f};
constexpr std::array<float, 3> kClipMean{0.48145466f, 0.4578275f, 0.40821073f};
constexpr std::array<float, 3> kClipStd{0.26862954f, 0.26130258f, 0.27577711f};

Preset make(std::string name, int resize_size, Interpolation interpolation,
            std::array<float, 3> mean, std::array<float, 3> std, std::string source) {
  Preset p;
  p.name = std::move(name);
  p.resize_size = resize_size;
  p.interpolation = interpolation;
  p.mean = mean;
  p.std = std;
  p.source = std::move(source);
  return p;
}

std::vector<Preset> make_table() {
  std::vector<Preset> table = {
      // VIP's forward takes [0,255]; it always applies Resize(256) + CenterCrop(224) (its
      // shape test compares torch.Size to a list, never equal), then /255 and ImageNet
      // Normalize, then the ResNet-50 whose fc is Linear(2048, 1024).
      make("vip", 256, Interpolation::kBilinear, kImagenetMean, kImagenetStd,
           "VIP (Ma et al. 2022) forward: [0,255] -> Resize(256), CenterCrop(224), /255, "
           "ImageNet mean/std; ResNet-50, fc 2048->1024"),
      // R3M's forward takes [0,255] 224x224 (its README: Resize(256), CenterCrop(224)), /255,
      // ImageNet Normalize; ResNet-50 with fc = Identity (2048).
      make("r3m", 256, Interpolation::kBilinear, kImagenetMean, kImagenetStd,
           "R3M (Nair et al. 2022): [0,255] 224x224 from Resize(256), CenterCrop(224); /255, "
           "ImageNet mean/std; ResNet-50, fc = Identity (2048)"),
      // LIV's transforms_tensor: Resize(224) + CenterCrop(224) + CLIP Normalize on [0,1];
      // the CLIP ModifiedResNet-50 image tower (1024).
      make("liv", 224, Interpolation::kBilinear, kClipMean, kClipStd,
           "LIV (Ma et al. 2023) transforms_tensor: [0,1] -> Resize(224), CenterCrop(224), "
           "CLIP mean/std; CLIP RN50 image tower (1024)"),
      // CLIP's own preprocess: bicubic Resize(224), CenterCrop(224), ToTensor, CLIP Normalize.
      make("clip-rn50", 224, Interpolation::kBicubic, kClipMean, kClipStd,
           "CLIP (Radford et al. 2021) preprocess: bicubic Resize(224), CenterCrop(224), [0,1], "
           "CLIP mean/std; RN50 image tower (1024)"),
      // torchvision ImageNet evaluation transform; pooled 2048-d features (fc removed).
      make("resnet50", 256, Interpolation::kBilinear, kImagenetMean, kImagenetStd,
           "torchvision ImageNet eval: Resize(256), CenterCrop(224), [0,1], ImageNet mean/std; "
           "ResNet-50 pooled features (2048)"),
      // --- Vision Transformers (run as torchscript:PATH; OpenCV 4.6 dnn cannot import them).
      // The UVD authors' preprocessors (zcczhang/UVD, uvd/models/preprocessors/*.py) all share
      // base.py Preprocessor.transform_images: uint8 -> float / 255, then T.Resize(224) with
      // antialias=True and torchvision's default bilinear kernel, then the model's Normalize,
      // with no centre crop. Their videos are read at 224 x 224 (uvd/__init__.py
      // get_uvd_subgoals: VideoReader(height=224, width=224)), so the crop here (224 from 224)
      // changes nothing on their frames; the "-squash" variants are that whole pipeline.
      // This differs from the models' own published transforms (bicubic Resize(256) +
      // CenterCrop(224)): those are the "-native" presets.
      //
      // UVD dinov2_preprocessor.py DINOv2Preprocessor: model_type "vitl14" via
      // torch.hub "facebookresearch/dinov2", T.Compose([T.Resize(224), normlayer]) with
      // ImageNet mean/std; the output is the hub forward(): the CLS token after the final norm.
      make("dinov2", 224, Interpolation::kBilinear, kImagenetMean, kImagenetStd,
           "UVD DINOv2Preprocessor (zcczhang/UVD dinov2_preprocessor.py): [0,1] -> Resize(224), "
           "ImageNet mean/std; DINOv2 ViT-L/14 CLS token after norm (1024; ViT-B/14: 768)"),
      // facebookresearch/dinov2 dinov2/data/transforms.py make_classification_eval_transform:
      // Resize(256, BICUBIC), CenterCrop(224), ToTensor, Normalize(IMAGENET_DEFAULT_MEAN/STD).
      make("dinov2-native", 256, Interpolation::kBicubic, kImagenetMean, kImagenetStd,
           "DINOv2 make_classification_eval_transform (facebookresearch/dinov2 "
           "dinov2/data/transforms.py): bicubic Resize(256), CenterCrop(224), [0,1], ImageNet "
           "mean/std"),
      // UVD vc1_preprocessor.py VC1Preprocessor: model_type "vc1_vitb" (ViT-B/16),
      // T.Compose([T.Resize(224), normlayer]) where normlayer = the last of VC-1's own
      // model_transforms, its Normalize([0.485, 0.456, 0.406], [0.229, 0.224, 0.225]).
      make("vc1", 224, Interpolation::kBilinear, kImagenetMean, kImagenetStd,
           "UVD VC1Preprocessor (zcczhang/UVD vc1_preprocessor.py): [0,1] -> Resize(224), VC-1's "
           "Normalize (ImageNet mean/std); VC-1 ViT-B/16 CLS token after norm (768)"),
      // facebookresearch/eai-vc vc_models/transforms/__init__.py vit_transforms(resize_size=256,
      // output_size=224): Resize(256, BICUBIC), CenterCrop(224), ToTensor, ImageNet Normalize;
      // conf/model/vc1_vitb.yaml and vc1_vitl.yaml use it with img_size 224.
      make("vc1-native", 256, Interpolation::kBicubic, kImagenetMean, kImagenetStd,
           "VC-1 vit_transforms (facebookresearch/eai-vc vc_models/transforms): bicubic "
           "Resize(256), CenterCrop(224), [0,1], ImageNet mean/std"),
      // openai/CLIP clip/clip.py _transform(n_px): Resize(n_px, BICUBIC), CenterCrop(n_px),
      // ToTensor, Normalize(CLIP mean/std); n_px = visual.input_resolution = 224 for ViT-B/32,
      // ViT-B/16 and ViT-L/14. (UVD's ClipPreprocessor defaults to RN50: see clip-rn50.)
      make("clip-vit", 224, Interpolation::kBicubic, kClipMean, kClipStd,
           "CLIP _transform(224) (openai/CLIP clip/clip.py): bicubic Resize(224), "
           "CenterCrop(224), [0,1], CLIP mean/std; projected CLS token (B/32, B/16: 512; "
           "L/14: 768)"),
      // torchvision ViT_B_16_Weights.IMAGENET1K_V1: ImageClassification(crop_size=224) with its
      // defaults resize_size=256, BILINEAR, ImageNet mean/std (torchvision/transforms/_presets.py);
      // the 768-d CLS token with heads = Identity.
      make("vit-b16", 256, Interpolation::kBilinear, kImagenetMean, kImagenetStd,
           "torchvision ViT_B_16 IMAGENET1K_V1: Resize(256), CenterCrop(224), [0,1], ImageNet "
           "mean/std; CLS token, heads removed (768)"),
  };
  // Squash variants: what the UVD authors' pipeline feeds when it reads videos at 224 x 224.
  const std::size_t base_count = table.size();
  for (std::size_t i = 0; i < base_count; ++i) {
    Preset p = table[i];
    p.name += "-squash";
    p.resize = ResizeMode::kSquash;
    p.resize_size = p.input_size;
    p.source = "as " + table[i].name + ", but frames squashed to 224x224 (aspect ignored)";
    table.push_back(std::move(p));
  }
  return table;
}

const char* to_string(ResizeMode mode) {
  return mode == ResizeMode::kSquash ? "squash" : "shorter_side_crop";
}

const char* to_string(Interpolation interpolation) {
  return interpolation == Interpolation::kBicubic ? "bicubic" : "bilinear";
}

template <typename T>
T field(const nlohmann::json& json, const char* name, T fallback) {
  if (!json.contains(name)) return fallback;
  try {
    return json.at(name).get<T>();
  } catch (const nlohmann::json::exception&) {
    throw std::invalid_argument(
        fmt::format("preset.{}: wrong type ({})", name, json.at(name).type_name()));
  }
}

std::array<float, 3> triple(const nlohmann::json& json, const char* name,
                            std::array<float, 3> fallback) {
  if (!json.contains(name)) return fallback;
  const auto& value = json.at(name);
  if (!value.is_array() || value.size() != 3 || !value[0].is_number() || !value[1].is_number() ||
      !value[2].is_number())
    throw std::invalid_argument(fmt::format("preset.{}: expected an array of 3 numbers", name));
  return {value[0].get<float>(), value[1].get<float>(), value[2].get<float>()};
}

}  // namespace

const std::vector<Preset>& builtin_presets() {
  static const std::vector<Preset> table = make_table();
  return table;
}

const Preset& preset_by_name(std::string_view name) {
  std::string known;
  for (const Preset& p : builtin_presets()) {
    if (p.name == name) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument(fmt::format("preset: unknown name '{}'; known: {}", name, known));
}

void validate(const Preset& p) {
  if (p.input_size < 8 || p.input_size > 4096)
    throw std::invalid_argument(
        fmt::format("preset.input_size: must be in [8, 4096], got {}", p.input_size));
  if (p.resize == ResizeMode::kShorterSideCrop &&
      (p.resize_size < p.input_size || p.resize_size > 8192))
    throw std::invalid_argument(
        fmt::format("preset.resize_size: must be in [input_size, 8192], got {}", p.resize_size));
  if (!std::isfinite(p.scale) || p.scale <= 0)
    throw std::invalid_argument("preset.scale: must be finite and positive");
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(p.mean[c])) throw std::invalid_argument("preset.mean: must be finite");
    if (!std::isfinite(p.std[c]) || p.std[c] <= 0)
      throw std::invalid_argument("preset.std: must be finite and positive");
  }
}

Preset preset_from_json(const nlohmann::json& json) {
  if (json.is_string()) return preset_by_name(json.get<std::string>());
  if (!json.is_object()) throw std::invalid_argument("preset: expected a preset name or an object");
  static const char* const kKnown[] = {"base",       "name",          "resize", "resize_size",
                                       "input_size", "interpolation", "bgr",    "scale",
                                       "mean",       "std",           "source"};
  for (const auto& item : json.items()) {
    if (std::find_if(std::begin(kKnown), std::end(kKnown),
                     [&](const char* k) { return item.key() == k; }) == std::end(kKnown))
      throw std::invalid_argument(fmt::format("preset.{}: unknown field", item.key()));
  }
  Preset p =
      json.contains("base") ? preset_by_name(field<std::string>(json, "base", "")) : Preset{};
  p.name = field<std::string>(json, "name", p.name.empty() ? "custom" : p.name + "-custom");
  const std::string resize = field<std::string>(json, "resize", to_string(p.resize));
  if (resize == "squash") {
    p.resize = ResizeMode::kSquash;
  } else if (resize == "shorter_side_crop") {
    p.resize = ResizeMode::kShorterSideCrop;
  } else {
    throw std::invalid_argument(
        fmt::format("preset.resize: '{}' is not 'shorter_side_crop' or 'squash'", resize));
  }
  p.input_size = field<int>(json, "input_size", p.input_size);
  p.resize_size = field<int>(json, "resize_size",
                             p.resize == ResizeMode::kSquash ? p.input_size : p.resize_size);
  const std::string interpolation =
      field<std::string>(json, "interpolation", to_string(p.interpolation));
  if (interpolation == "bilinear") {
    p.interpolation = Interpolation::kBilinear;
  } else if (interpolation == "bicubic") {
    p.interpolation = Interpolation::kBicubic;
  } else {
    throw std::invalid_argument(
        fmt::format("preset.interpolation: '{}' is not 'bilinear' or 'bicubic'", interpolation));
  }
  p.bgr = field<bool>(json, "bgr", p.bgr);
  p.scale = field<float>(json, "scale", p.scale);
  p.mean = triple(json, "mean", p.mean);
  p.std = triple(json, "std", p.std);
  p.source = field<std::string>(json, "source", p.source);
  validate(p);
  return p;
}

nlohmann::json preset_to_json(const Preset& p) {
  return {{"name", p.name},
          {"resize", to_string(p.resize)},
          {"resize_size", p.resize_size},
          {"input_size", p.input_size},
          {"interpolation", to_string(p.interpolation)},
          {"bgr", p.bgr},
          {"scale", p.scale},
          {"mean", p.mean},
          {"std", p.std},
          {"source", p.source}};
}

std::string preset_identity(const Preset& preset) {
  nlohmann::json json = preset_to_json(preset);
  json.erase("name");
  json.erase("source");
  return json.dump();
}

cv::Mat preprocess(const cv::Mat& rgb, const Preset& p) {
  if (rgb.empty() || rgb.type() != CV_8UC3)
    throw std::invalid_argument("image: expected a non-empty 8-bit 3-channel RGB image");
  // torchvision Resize(S): the shorter side becomes S, the longer int(S * long / short).
  int out_w = p.input_size;
  int out_h = p.input_size;
  if (p.resize == ResizeMode::kShorterSideCrop) {
    const bool wide = rgb.cols >= rgb.rows;
    const int shorter = wide ? rgb.rows : rgb.cols;
    const int longer = wide ? rgb.cols : rgb.rows;
    const int new_long = static_cast<int>(static_cast<long long>(p.resize_size) * longer / shorter);
    out_w = wide ? new_long : p.resize_size;
    out_h = wide ? p.resize_size : new_long;
  }
  // torchvision CenterCrop: offsets int(round((size - crop) / 2)), round half to even.
  const int left = static_cast<int>(std::nearbyint((out_w - p.input_size) / 2.0));
  const int top = static_cast<int>(std::nearbyint((out_h - p.input_size) / 2.0));
  cv::Mat value;
  rgb.convertTo(value, CV_32FC3);
  const cv::Mat resized = resize_antialiased(value, out_w, out_h, p.interpolation,
                                             {left, top, p.input_size, p.input_size});

  const int s = p.input_size;
  const int dims[] = {1, 3, s, s};
  cv::Mat blob(4, dims, CV_32F);
  for (int c = 0; c < 3; ++c) {
    const int source = p.bgr ? 2 - c : c;
    const float a = p.scale / p.std[source];
    const float b = -p.mean[source] / p.std[source];
    float* out = blob.ptr<float>(0, c);
    for (int y = 0; y < s; ++y) {
      const auto* in = resized.ptr<cv::Vec3f>(y);
      for (int x = 0; x < s; ++x) out[y * s + x] = in[x][source] * a + b;
    }
  }
  return blob;
}

}  // namespace uvd::encode
