#include "clients/policy/rl_checkpoint.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace uvd::policy {
namespace {

namespace fs = std::filesystem;

void write_replacing(const fs::path& file, const std::string& text) {
  const fs::path temporary = file.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error(temporary.string() + ": cannot write");
  }
  fs::rename(temporary, file);
}

}  // namespace

nlohmann::json curve_json(const std::vector<CurvePoint>& curve) {
  nlohmann::json points = nlohmann::json::array();
  for (const CurvePoint& p : curve)
    points.push_back({{"env_steps", p.env_steps},
                      {"episodes", p.episodes},
                      {"return", p.episode_return},
                      {"success", p.success},
                      {"completion", p.completion}});
  return points;
}

std::string checkpoint_dir(const std::string& out) {
  return (fs::path(out) / "checkpoint").string();
}

nlohmann::json evaluation_json(const RlEvaluation& e) {
  return {{"episodes", e.episodes},
          {"return", e.episode_return},
          {"success", e.success},
          {"completion", e.completion}};
}

nlohmann::json times_json(const RlProgress& p) {
  return {
      {"physics_seconds", p.env_times.physics}, {"physics_wait_seconds", p.env_times.physics_wait},
      {"render_seconds", p.env_times.render},   {"encoder_seconds", p.env_times.encode},
      {"reward_seconds", p.env_times.reward},   {"act_seconds", p.act_seconds},
      {"update_seconds", p.update_seconds},     {"train_seconds", p.seconds},
      {"train_cpu_seconds", p.cpu_seconds}};
}

void save_checkpoint(const std::string& out, const PpoAgent& agent, const RlCheckpoint& state) {
  const fs::path dir = checkpoint_dir(out);
  std::error_code error;
  fs::create_directories(dir, error);
  if (error) throw std::runtime_error(dir.string() + ": cannot create: " + error.message());
  const fs::path agent_file = dir / "agent.pt";
  agent.save(agent_file.string() + ".tmp");
  fs::rename(agent_file.string() + ".tmp", agent_file);
  const RlProgress& p = state.progress;
  const nlohmann::json j = {
      {"settings", state.settings},  {"env_steps", p.env_steps},
      {"updates", p.updates},        {"episodes", p.episodes},
      {"times", times_json(p)},      {"evaluation_before", evaluation_json(state.before)},
      {"curve", curve_json(p.curve)}};
  write_replacing(dir / "progress.json", j.dump(2) + "\n");
}

RlCheckpoint load_checkpoint(const std::string& out, PpoAgent& agent,
                             const nlohmann::json& settings) {
  const fs::path dir = checkpoint_dir(out);
  const std::string where = "--resume: " + dir.string() + ": ";
  std::ifstream in(dir / "progress.json");
  if (!in) throw std::invalid_argument(where + "no progress.json (nothing to resume)");
  RlCheckpoint state;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    state.settings = j.at("settings");
    for (const auto& [key, value] : settings.items()) {
      if (!state.settings.contains(key) || state.settings.at(key) != value)
        throw std::invalid_argument(
            where + "setting '" + key + "' was " +
            (state.settings.contains(key) ? state.settings.at(key).dump() : std::string("absent")) +
            ", now " + value.dump() + " (a resumed run keeps them)");
    }
    RlProgress& p = state.progress;
    p.env_steps = j.at("env_steps").get<std::int64_t>();
    p.updates = j.at("updates").get<int>();
    p.episodes = j.at("episodes").get<std::uint64_t>();
    const nlohmann::json& t = j.at("times");
    p.env_times.physics = t.at("physics_seconds").get<double>();
    p.env_times.physics_wait = t.value("physics_wait_seconds", 0.0);  // absent before its time
    p.env_times.render = t.at("render_seconds").get<double>();
    p.env_times.encode = t.at("encoder_seconds").get<double>();
    p.env_times.reward = t.at("reward_seconds").get<double>();
    p.act_seconds = t.at("act_seconds").get<double>();
    p.update_seconds = t.at("update_seconds").get<double>();
    p.seconds = t.at("train_seconds").get<double>();
    p.cpu_seconds = t.at("train_cpu_seconds").get<double>();
    const nlohmann::json& b = j.at("evaluation_before");
    state.before = {b.at("episodes").get<int>(), b.at("return").get<double>(),
                    b.at("success").get<double>(), b.at("completion").get<double>()};
    for (const nlohmann::json& c : j.at("curve"))
      p.curve.push_back({c.at("env_steps").get<std::int64_t>(), c.at("episodes").get<int>(),
                         c.at("return").get<double>(), c.at("success").get<double>(),
                         c.at("completion").get<double>()});
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(where + "progress.json is malformed: " + e.what());
  }
  try {
    agent.load((dir / "agent.pt").string());
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument("--resume: " + std::string(e.what()));
  }
  return state;
}

}  // namespace uvd::policy
