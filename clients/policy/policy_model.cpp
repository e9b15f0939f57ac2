#include "clients/policy/policy_model.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numeric>
#include <stdexcept>

#include "daemon/report/plot.h"

namespace uvd::policy {
namespace fs = std::filesystem;
namespace {

constexpr const char* kWeights = "policy.pt";
constexpr const char* kCard = "card.json";
constexpr const char* kLossCurve = "loss_curve.png";

nlohmann::json to_json(const ModelCard& c) {
  return {{"encoder", c.encoder},
          {"encoder_fingerprint", c.encoder_fingerprint},
          {"subgoal_encoder", c.subgoal_encoder},
          {"embedding_dim", c.dims.embedding_dim},
          {"proprio_dim", c.dims.proprio_dim},
          {"action_dim", c.dims.action_dim},
          {"input_dim", c.dims.input_dim},
          {"parameters", c.parameters},
          {"architecture",
           "[P phi(o), P phi(g)] (P: PCA to input_dim if > 0) -> BatchNorm1d; proprio -> "
           "Linear(512) + LayerNorm + Tanh; "
           "MLP [1024, 512, 256] ReLU; Tanh action"},
          {"labels", c.labels},
          {"data", c.data},
          {"training_orders", c.training_orders},
          {"demos", c.demos},
          {"samples", c.samples},
          {"steps", c.steps},
          {"batch_size", c.batch_size},
          {"learning_rate", c.learning_rate},
          {"weight_decay", c.weight_decay},
          {"max_grad_norm", c.max_grad_norm},
          {"seed", c.seed},
          {"drop_idle", c.drop_idle},
          {"dropped_idle", c.dropped_idle},
          {"proprio_ignored", c.proprio_ignored},
          {"grasp_weight", c.grasp_weight},
          {"grasp_lead", c.grasp_lead},
          {"final_loss", c.final_loss},
          {"train_seconds", c.train_seconds},
          {"threads", c.threads}};
}

ModelCard from_json(const nlohmann::json& j) {
  ModelCard c;
  c.encoder = j.at("encoder").get<std::string>();
  c.encoder_fingerprint = j.at("encoder_fingerprint").get<std::string>();
  c.subgoal_encoder = j.value("subgoal_encoder", std::string());
  c.dims.embedding_dim = j.at("embedding_dim").get<int>();
  c.dims.proprio_dim = j.at("proprio_dim").get<int>();
  c.dims.action_dim = j.at("action_dim").get<int>();
  c.dims.input_dim = j.value("input_dim", 0);
  c.parameters = j.value("parameters", std::int64_t{0});
  c.labels = j.at("labels").get<std::string>();
  c.data = j.value("data", "");
  c.training_orders = j.value("training_orders", std::vector<std::string>{});
  c.demos = j.value("demos", 0);
  c.samples = j.value("samples", 0);
  c.steps = j.value("steps", 0);
  c.batch_size = j.value("batch_size", 0);
  c.learning_rate = j.value("learning_rate", 0.0);
  c.weight_decay = j.value("weight_decay", 0.0);
  c.max_grad_norm = j.value("max_grad_norm", 0.0);
  c.seed = j.value("seed", std::uint64_t{0});
  c.drop_idle = j.value("drop_idle", 0.0);
  c.dropped_idle = j.value("dropped_idle", 0);
  c.proprio_ignored = j.value("proprio_ignored", std::vector<int>{});
  c.grasp_weight = j.value("grasp_weight", 1);
  c.grasp_lead = j.value("grasp_lead", 0);
  c.final_loss = j.value("final_loss", 0.0);
  c.train_seconds = j.value("train_seconds", 0.0);
  c.threads = j.value("threads", 0);
  return c;
}

void write_loss_curve(const fs::path& path, const ModelCard& card,
                      const std::vector<double>& losses) {
  report::LinePlot plot;
  plot.title = "policy training loss (" + card.labels + " labels, encoder " + card.encoder + ")";
  plot.x_label = "step";
  plot.y_label = "MSE of normalised actions";
  plot.size = cv::Size(1200, 600);
  report::LineSeries series;
  series.colour = report::palette(0);
  series.label = "loss per step";
  series.width = 1.5;
  for (std::size_t i = 0; i < losses.size(); ++i) {
    series.x.push_back(static_cast<double>(i + 1));
    series.y.push_back(losses[i]);
  }
  plot.series.push_back(series);
  plot.y_range = std::make_pair(0.0, *std::max_element(losses.begin(), losses.end()) * 1.05);
  report::write_png(path.string(), report::render_line_plot(plot));
}

}  // namespace

double final_loss(const std::vector<double>& losses) {
  if (losses.empty()) return 0.0;
  const std::size_t tail = std::max<std::size_t>(1, losses.size() / 20);
  return std::accumulate(losses.end() - tail, losses.end(), 0.0) / tail;
}

void save_policy_model(const std::string& dir, const Policy& policy, const ModelCard& card,
                       const std::vector<double>& losses) {
  const fs::path root(dir);
  fs::create_directories(root);
  policy.save((root / kWeights).string());
  std::ofstream out(root / kCard);
  out << to_json(card).dump(2) << "\n";
  if (!out) throw std::runtime_error("cannot write " + (root / kCard).string());
  if (!losses.empty()) write_loss_curve(root / kLossCurve, card, losses);
}

PolicyModel load_policy_model(const std::string& dir, const encode::Encoder& encoder) {
  const fs::path card_path = fs::path(dir) / kCard;
  std::ifstream in(card_path);
  if (!in) throw std::invalid_argument("--model: no " + card_path.string());
  ModelCard card;
  try {
    card = from_json(nlohmann::json::parse(in));
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(card_path.string() + ": " + e.what());
  }
  if (card.encoder_fingerprint != encoder.fingerprint()) {
    throw std::invalid_argument(
        "--model: " + dir + " was trained with encoder '" + card.encoder + "' (fingerprint " +
        card.encoder_fingerprint + "), but the encoder in use is '" + encoder.name() +
        "' (fingerprint " + encoder.fingerprint() + "); embeddings would not be comparable");
  }
  if (card.dims.embedding_dim != encoder.dim()) {
    throw std::invalid_argument(card_path.string() + ": embedding_dim " +
                                std::to_string(card.dims.embedding_dim) + " != encoder dim " +
                                std::to_string(encoder.dim()));
  }
  Policy policy(card.dims, 0);
  policy.load((fs::path(dir) / kWeights).string());
  return PolicyModel{std::move(policy), std::move(card)};
}

}  // namespace uvd::policy
