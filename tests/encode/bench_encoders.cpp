/// @file Encoder throughput: frames/s of the pixel, ONNX (ResNet-50) and TorchScript (ViT-B/16)
/// encoders at batch 1 and 16, decode and preprocessing rates, and PyTorch on the same exported
/// models in the same run.
///
/// Usage: bench_encoders [--model PATH.onnx] [--uvd-root DIR] [--torch-seconds S]
///                       [google benchmark flags]
/// Without --model a random-weight ResNet-50 (VIP preset) is exported to a temporary folder
/// with deploy/export_encoder.py, and a random-weight torchvision ViT-B/16 always is (same seed
/// as the torch side, so both run the same network).

#include <benchmark/benchmark.h>
#include <fmt/format.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "daemon/encode/encoder.h"
#include "daemon/encode/preset.h"
#include "daemon/options/last_resort.h"
#include "proto_lcm/image_decode.h"
#include "tests/fixtures/test_media.h"

namespace {

namespace fs = std::filesystem;
using uvd::encode::Encoder;

constexpr double kResnet50Gflop = 8.2;  // per 224 x 224 frame (2 x 4.1 GMAC)
constexpr double kVitB16Gflop = 35.1;   // per 224 x 224 frame (2 x 17.56 GMAC, torchvision)
constexpr int kSeed = 3;

std::map<std::string, std::unique_ptr<Encoder>>& encoders() {
  static std::map<std::string, std::unique_ptr<Encoder>> instance;
  return instance;
}

// frames/s measured by our benchmarks, by "encoder/batch".
std::map<std::string, double>& results() {
  static std::map<std::string, double> instance;
  return instance;
}

// Inference only: the pipeline overlaps preprocessing (measured separately) with it.
void bench_embed(benchmark::State& state, const std::string& key) {
  Encoder& encoder = *encoders().at(key);
  const int batch = static_cast<int>(state.range(0));
  std::vector<cv::Mat> inputs;
  for (int i = 0; i < batch; ++i)
    inputs.push_back(encoder.preprocess(uvd::encode::testing::textured_image(640, 480, i)));
  encoder.embed(inputs);  // warm-up: allocation for this batch shape
  for (auto _ : state) benchmark::DoNotOptimize(encoder.embed(inputs));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * batch,
                                                  benchmark::Counter::kIsRate);
}

// The pixel encoder does its work in preprocess(): time the whole encode() of 640x480 frames.
void bench_encode(benchmark::State& state, const std::string& key) {
  Encoder& encoder = *encoders().at(key);
  const int batch = static_cast<int>(state.range(0));
  std::vector<cv::Mat> frames;
  for (int i = 0; i < batch; ++i)
    frames.push_back(uvd::encode::testing::textured_image(640, 480, i));
  for (auto _ : state) benchmark::DoNotOptimize(encoder.encode(frames));
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()) * batch,
                                                  benchmark::Counter::kIsRate);
}

void bench_preprocess(benchmark::State& state) {
  const uvd::encode::Preset& preset = uvd::encode::preset_by_name("vip");
  const cv::Mat frame = uvd::encode::testing::textured_image(640, 480, 1);
  for (auto _ : state) benchmark::DoNotOptimize(uvd::encode::preprocess(frame, preset));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

void bench_decode_jpeg(benchmark::State& state) {
  cv::Mat bgr;
  cv::cvtColor(uvd::encode::testing::textured_image(640, 480, 2), bgr, cv::COLOR_RGB2BGR);
  std::vector<std::uint8_t> bytes;
  cv::imencode(".jpg", bgr, bytes);
  for (auto _ : state)
    benchmark::DoNotOptimize(uvd::proto::decode_image(uvd::proto::PixelFormat::kJpeg, 0, 0, 0,
                                                      bytes.data(), bytes.size()));
  state.counters["frames/s"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}

/// Collects frames/s of every run for the summary table.
class Collector : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      const auto it = run.counters.find("frames/s");
      if (it == run.counters.end()) continue;
      // "embed_onnx/16/min_time:3.000/real_time" -> "embed_onnx/16"
      std::string name = run.benchmark_name();
      for (const char* suffix : {"/min_time", "/real_time"})
        if (const auto at = name.find(suffix); at != std::string::npos) name.resize(at);
      results()[name] = it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
};

std::string run_command(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) out += buffer;
  pclose(pipe);
  return out;
}

/// Peak FP32 FLOP/s of the cores we may use: cores x clock x FLOP/cycle/core, where FLOP/cycle
/// comes from the vector ISA in /proc/cpuinfo (AMD Zen 4 runs AVX-512 on two 256-bit FMA
/// pipes: 32; Intel AVX-512 servers have two 512-bit FMA units: 64; AVX2+FMA: 32).
struct Peak {
  double gflops = 0;
  std::string how;
};

Peak cpu_peak(int cores) {
  std::ifstream in("/proc/cpuinfo");
  std::string line, flags, vendor, model;
  double mhz = 0;
  while (std::getline(in, line)) {
    const auto value = [&] { return line.substr(line.find(':') + 2); };
    if (line.rfind("flags", 0) == 0 && flags.empty()) flags = " " + value() + " ";
    if (line.rfind("vendor_id", 0) == 0 && vendor.empty()) vendor = value();
    if (line.rfind("model name", 0) == 0 && model.empty()) model = value();
    if (line.rfind("cpu MHz", 0) == 0 && mhz == 0) mhz = std::atof(value().c_str());
  }
  const bool avx512 = flags.find(" avx512f ") != std::string::npos;
  const bool fma = flags.find(" fma ") != std::string::npos;
  const bool amd = vendor.find("AMD") != std::string::npos;
  double per_cycle = fma ? 32 : 16;
  std::string isa = fma ? "AVX2 FMA: 2 x 256-bit FMA" : "AVX: 256-bit add + mul";
  if (avx512 && !amd) {
    per_cycle = 64;
    isa = "AVX-512: 2 x 512-bit FMA";
  } else if (avx512) {
    isa = "AVX-512 on AMD (Zen 4 double-pumped): 2 x 256-bit FMA";
  }
  Peak p;
  p.gflops = cores * mhz / 1000.0 * per_cycle;
  p.how = fmt::format("{} ({}), {} cores x {:.2f} GHz x {:.0f} FP32 FLOP/cycle ({})", model, vendor,
                      cores, mhz / 1000.0, per_cycle, isa);
  return p;
}

// A model exported by deploy/export_encoder.py with random weights (seed kSeed, the same as the
// PyTorch side's), kept in a temporary folder between runs.
std::string exported_model(const std::string& script, const std::string& preset,
                           const std::string& file) {
  const fs::path dir = fs::temp_directory_path() / "uvd_bench_encoders";
  fs::create_directories(dir);
  const std::string model = (dir / file).string();
  if (fs::exists(model)) return model;
  std::cerr << "exporting a random-weight " << preset << " to " << model << "\n";
  if (std::system(fmt::format("/usr/bin/python3 {} --preset {} --random-weights --seed {} --out {}",
                              script, preset, kSeed, model)
                      .c_str()) != 0)
    throw std::runtime_error("export of " + preset + " failed; pass --model PATH.onnx");
  return model;
}

// PyTorch frames/s by batch ("1", "16") for the same architecture and weights, or null.
nlohmann::json torch_frames_per_second(const std::string& script, const std::string& preset,
                                       int cores, double seconds) {
  std::cerr << "running PyTorch " << preset << " (" << cores << " threads)...\n";
  const std::string out = run_command(
      fmt::format("/usr/bin/python3 {} --preset {} --random-weights --seed {} --bench-torch 1,16 "
                  "--bench-threads {} --bench-seconds {} 2>/dev/null",
                  script, preset, kSeed, cores, seconds));
  try {
    return nlohmann::json::parse(out.substr(out.find('{')))["frames_per_second"];
  } catch (const std::exception&) {
    std::cerr << "PyTorch side unavailable (python3-torch missing?); no ratio\n";
    return nullptr;
  }
}

// One model of the summary table: our encoder's benchmark key, its row label, its FLOP count
// and the export_encoder.py preset the PyTorch side runs.
struct Row {
  std::string key;
  std::string label;
  double gflop_per_frame;
  std::string torch_preset;
};

// The program; main() adds the last-resort handler.
int run(int argc, char** argv) {
  std::string model;
  fs::path root = UVD_SOURCE_DIR;
  double torch_seconds = 4.0;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--model" && i + 1 < argc) {
      model = argv[++i];
    } else if (arg == "--uvd-root" && i + 1 < argc) {
      root = argv[++i];
    } else if (arg == "--torch-seconds" && i + 1 < argc) {
      torch_seconds = std::atof(argv[++i]);
    } else {
      rest.push_back(argv[i]);
    }
  }
  const std::string script = (root / "deploy" / "export_encoder.py").string();
  const int cores = static_cast<int>(std::thread::hardware_concurrency());
  if (model.empty()) model = exported_model(script, "vip", "vip.onnx");
  const std::string vit = exported_model(script, "vit-b16", "vit-b16.pt");

  encoders()["pixel"] = uvd::encode::make_encoder("pixel");
  encoders()["onnx"] = uvd::encode::make_encoder("onnx:" + model, {cores, 16});
  encoders()["torchscript"] = uvd::encode::make_encoder("torchscript:" + vit, {cores, 16});
  benchmark::RegisterBenchmark("decode_jpeg_640x480", bench_decode_jpeg);
  benchmark::RegisterBenchmark("preprocess_vip_640x480", bench_preprocess);
  for (const int batch : {1, 16}) {
    benchmark::RegisterBenchmark("encode_pixel", bench_encode, std::string("pixel"))
        ->Arg(batch)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    for (const char* key : {"onnx", "torchscript"})
      benchmark::RegisterBenchmark(fmt::format("embed_{}", key).c_str(), bench_embed,
                                   std::string(key))
          ->Arg(batch)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(batch == 1 ? 3.0 : 6.0)
          ->UseRealTime();
  }

  int bench_argc = static_cast<int>(rest.size());
  benchmark::Initialize(&bench_argc, rest.data());
  Collector reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);

  // PyTorch on the same architectures and weights (same seed), same threads, same run.
  const std::vector<Row> rows = {
      {"embed_onnx", "onnx ResNet-50 (vip)", kResnet50Gflop, "vip"},
      {"embed_torchscript", "torchscript ViT-B/16", kVitB16Gflop, "vit-b16"},
  };
  const Peak peak = cpu_peak(cores);
  std::vector<nlohmann::json> torch;
  for (const Row& row : rows)
    torch.push_back(torch_frames_per_second(script, row.torch_preset, cores, torch_seconds));

  std::cout << "\nEncoder throughput (" << cores << " threads; OpenCV " << cv::getNumThreads()
            << " threads)\n";
  std::cout << fmt::format("{:<26} {:>6} {:>10} {:>10} {:>9} {:>8} {:>8}\n", "encoder", "batch",
                           "frames/s", "torch f/s", "vs torch", "GFLOP/s", "% peak");
  for (std::size_t r = 0; r < rows.size(); ++r) {
    for (const int batch : {1, 16}) {
      const std::string key = fmt::format("{}/{}", rows[r].key, batch);
      if (!results().count(key)) continue;
      const double fps = results()[key];
      const double gflops = fps * rows[r].gflop_per_frame;
      std::string torch_fps = "-", ratio = "-";
      if (torch[r].is_object() && torch[r].contains(std::to_string(batch))) {
        const double t = torch[r][std::to_string(batch)].get<double>();
        torch_fps = fmt::format("{:.2f}", t);
        ratio = fmt::format("{:.2f}x", fps / t);
      }
      std::cout << fmt::format("{:<26} {:>6} {:>10.2f} {:>10} {:>9} {:>8.1f} {:>7.1f}%\n",
                               rows[r].label, batch, fps, torch_fps, ratio, gflops,
                               100.0 * gflops / peak.gflops);
    }
  }
  for (const int batch : {1, 16}) {
    const std::string key = fmt::format("encode_pixel/{}", batch);
    if (results().count(key))
      std::cout << fmt::format(
          "{:<26} {:>6} {:>10.0f}   (640x480 frames, preprocessing included)\n", "pixel", batch,
          results()[key]);
  }
  for (const char* key : {"decode_jpeg_640x480", "preprocess_vip_640x480"})
    if (results().count(key))
      std::cout << fmt::format("{:<26} {:>6} {:>10.0f}   (one thread)\n", key, 1, results()[key]);
  std::cout << fmt::format("peak {:.1f} GFLOP/s: {}\n", peak.gflops, peak.how);
  std::cout << "ResNet-50 counted at " << kResnet50Gflop << " GFLOP and ViT-B/16 at "
            << kVitB16Gflop << " GFLOP per 224x224 frame\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return uvd::options::run_main("bench_encoders", [&] { return run(argc, argv); });
}
