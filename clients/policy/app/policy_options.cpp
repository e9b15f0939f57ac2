/// @file The option table of uvd-policy and the subcommands it declares.

#include "clients/policy/app/policy_options.h"

#include <cstdint>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "daemon/core/reward.h"
#include "daemon/options/decompose_options.h"
#include "daemon/options/option_table.h"
#include "proto_lcm/channels.h"
#include "proto_lcm/lcm_url.h"

namespace uvd::policy {
namespace {

using C = PolicyConfig;

constexpr options::DecomposeFields<PolicyConfig> kDecomposeFields{&C::min_interval, &C::gamma,
                                                                  &C::window, &C::normalize};

constexpr std::uint64_t kMaxSeed = UINT64_MAX / 2;

// Docs of the options `table` gives its own defaults (declared twice, one text).
constexpr const char* kProprioIgnoreDoc =
    "Proprioception entries the policy does not see, comma-separated: the sim's names (ee_x "
    "ee_y ee_z ee_vx ee_vy ee_vz finger_l finger_r) or 0-based indices";
constexpr const char* kGraspWeightDoc =
    "Frames where the demonstrator closes its gripper on a handle are drawn this many times as "
    "often as the others (1 = as often)";
constexpr const char* kDeltaDoc = "Goal relay: budget tolerance (steps)";
constexpr const char* kBatchSizeDoc = "Samples per step";
constexpr const char* kLearningRateDoc = "Initial AdamW learning rate (cosine decay to 0)";
constexpr const char* kDropIdleDoc =
    "Leave out of training the idle steps: displacement under this (m), gripper unchanged (0 = "
    "keep all)";
constexpr const char* kInputDimDoc =
    "Project embeddings to this many principal components of the training frames before the "
    "network (0 = none)";
constexpr const char* kGraspLeadDoc =
    "Label each grasp this many frames earlier: the frames before the demonstrator closes its "
    "gripper say \"close\" too (0 = as recorded)";

options::OptionTable<PolicyConfig> build_table() {
  using options::flag;
  using options::number;
  using options::text;
  const TrainOptions train;
  const RelayParams relay;
  const PpoParams ppo;
  return options::join_tables<PolicyConfig>({
      {
          text("data", &C::data, "", "folder",
               "Dataset folder: your own (docs/policies.md#your-own-data) or `uvd-sim generate`'s"),
          text("out", &C::out, "", "folder", "Model folder to write"),
          text("model", &C::model, "", "folder", "Model folder written by `uvd-policy train`"),
          text("labels", &C::labels, "uvd", "final|uvd|uniform:W|random|oracle",
               "Goal labels for training"),
          text("goals", &C::goals, "", "final|uvd|uniform:W|random|oracle",
               "Subgoals to relay (empty = the model's label method)"),
          text("encoder", &C::encoder, "pixel", "pixel|kitchen|onnx:PATH|torchscript:PATH",
               "Frozen visual encoder (must match the model's)"),
          text("subgoal-encoder", &C::subgoal_encoder, "", "pixel|kitchen|onnx:PATH|...",
               "Encoder whose embeddings UVD decomposes into subgoals (uvd labels and the "
               "subgoals rollouts follow; the policy still sees --encoder's); empty = --encoder "
               "(evaluate: the model's)"),
          number("steps", &C::steps, train.steps, 1, 10000000, "Optimiser steps"),
          number("batch-size", &C::batch_size, train.batch_size, 2, 65536, kBatchSizeDoc),
          number("lr", &C::learning_rate, train.learning_rate, 1e-12, 10.0, kLearningRateDoc),
          number("weight-decay", &C::weight_decay, train.weight_decay, 0.0, 10.0,
                 "AdamW weight decay"),
          number("max-grad-norm", &C::max_grad_norm, train.max_grad_norm, 1e-12, 1e12,
                 "Gradient norm clipping"),
          number("seed", &C::seed, train.seed, 0, kMaxSeed,
                 "Seed (weights, batches, random labels)"),
          number("drop-idle", &C::drop_idle, train.drop_idle, 0.0, 1.0, kDropIdleDoc),
          number("input-dim", &C::input_dim, train.input_dim, 0, 65536, kInputDimDoc),
          text("proprio-ignore", &C::proprio_ignore, "", "entries", kProprioIgnoreDoc),
          number("grasp-weight", &C::grasp_weight, train.grasp_weight, 1, 10000, kGraspWeightDoc),
          number("grasp-lead", &C::grasp_lead, train.grasp_lead, 0, 100, kGraspLeadDoc),
      },
      options::decompose_options(kDecomposeFields),
      {
          number("rollouts", &C::rollouts, 2, 1, 10000, "Rollouts per conditioning demo"),
          options::choice("start", &C::start, "new", {"new", "demo"},
                          "Rollouts start from new initial states (from --seed) or from the "
                          "conditioning demo's own (the authors' protocol; --rollouts 1)"),
          number("new-start-rollouts", &C::new_start_rollouts, 1, 0, 10000,
                 "Extra columns: rollouts per order from new initial states, following a "
                 "conditioning demo never trained on (0 = none)"),
          number("max-steps", &C::max_steps, 600, 1, 100000, "Step limit per rollout"),
          // Bounds as uvdd's --epsilon and --delta.
          number("epsilon", &C::epsilon, relay.epsilon, 1e-9, 10.0,
                 "Goal relay: normalised distance under which a subgoal is reached"),
          number("delta", &C::delta, relay.delta, 0, 1000000, kDeltaDoc),
          number("threads", &C::threads, 0, 0, 256, "Torch threads (0 = libtorch's default)"),
          text("json", &C::json, "", "path", "Also write the result as JSON here"),
          text("lcm-url", &C::lcm_url, proto::default_lcm_url(), "LCM URL",
               "LCM provider URL (keep ttl=0 on one host)"),
          text("prefix", &C::prefix, proto::kDefaultPrefix, "channel prefix",
               "uvdd's channel prefix"),
          text("stream", &C::stream, "sim0", "stream id",
               "Stream whose observations and goals the policy answers"),
          number("goal-timeout-ms", &C::goal_timeout_ms, 3000, 1, 60000,
                 "Wait this long for uvdd's goal of an observation or a task's subgoals"),
          number("max-actions", &C::max_actions, std::int64_t{0}, std::int64_t{0},
                 std::int64_t{1} << 40, "Stop after this many actions (0 = until SIGINT/SIGTERM)"),
          flag("quiet", &C::quiet, false, "No progress bars, fewer lines"),
          text("tasks", &C::tasks, "microwave,kettle,bottom_burner,light_switch", "subtask names",
               "Task set: every order of it is a task (4 subtasks: 24 orders)"),
          text("methods", &C::methods, "final,uvd,uniform:30,random,oracle", "label methods",
               "Table rows: goal-label methods, comma-separated"),
          number("partitions", &C::partitions, 3, 1, 100,
                 "Partition seeds (each trains every method once)"),
          number("held-out", &C::held_out, 8, 1, 1000, "Out-of-domain orders per partition"),
          number("demos-per-order", &C::demos_per_order, 4, 1, 899,
                 "Training demonstrations per training order"),
          number("width", &C::width, 224, 16, 1024, "Camera image width (pixels)"),
          number("height", &C::height, 224, 16, 1024, "Camera image height (pixels)"),
          options::choice("timing", &C::timing, "human", {"human", "regular"},
                          "Demonstrator timing: human (speed per movement, pauses) or regular"),
          number("cell", &C::cell, -1, -1, 100000,
                 "Run only this cell (method x partitions + partition; -1 = all) into "
                 "OUT/cells/cell-I.json: one task of a job array"),
          flag("summarize", &C::summarize, false,
               "Make the table (table.json, table.png) of the cells in OUT/cells"),
          flag("list-cells", &C::list_cells, false,
               "Print the cells (index, method, partition) and exit"),
          number("dart-noise", &C::dart_noise, 0.005, 0.0, 0.05,
                 "Training demonstrations: DART noise added to the executed displacement (m, "
                 "std; the expert's own action is recorded)"),
      },
      {
          text("task-demo", &C::task_demo, "", "folder",
               "The task: one demonstration, an episode folder as `uvd-sim generate` writes it "
               "(its frames only: actions are never read)"),
          options::choice("reward", &C::reward, "uvd", {"uvd", "final"},
                          "Reward: uvd (Eq. 8 on the demo's UVD subgoals) or final (the same "
                          "formula with the last frame as the only goal: the GCRL baseline)"),
          number("envs", &C::envs, 8, 1, 256, "In-process kitchen environments, stepped together"),
          number("env-threads", &C::env_threads, 0, 0, 256,
                 "Threads stepping the environments' physics while the main thread renders "
                 "(0 = the main thread, in turn)"),
          options::choice("reward-source", &C::reward_source, "process", {"process", "bus"},
                          "Rewards and goals: computed in process, or uvdd's answers to each "
                          "environment's frames, streamed live as STREAM-i following the task "
                          "demo (recorded in uvdd first)"),
          text("reward-trace", &C::reward_trace, "", "path",
               "Write every training observation's reward as CSV here (env, episode, frame, "
               "goal, next goal, reward)"),
          number("env-steps", &C::env_steps, std::int64_t{200000}, std::int64_t{1},
                 std::int64_t{1} << 40,
                 "Environment steps in all, over every environment (whole rollouts)"),
          number("rollout-steps", &C::rollout_steps, ppo.rollout_steps, 1, 100000,
                 "Steps per environment between two PPO updates"),
          number("epochs", &C::epochs, ppo.epochs, 1, 1000, "PPO passes over each rollout"),
          number("minibatches", &C::minibatches, ppo.minibatches, 1, 100000,
                 "Minibatches per PPO pass"),
          number("discount", &C::discount, ppo.discount, 1e-6, 1.0, "Discount of the return"),
          number("gae-lambda", &C::gae_lambda, ppo.gae_lambda, 0.0, 1.0,
                 "Lambda of generalised advantage estimation"),
          number("clip", &C::clip, ppo.clip, 1e-6, 10.0, "PPO ratio clipping"),
          number("value-coef", &C::value_coef, ppo.value_coef, 0.0, 1000.0,
                 "Weight of the value loss"),
          number("entropy-coef", &C::entropy_coef, ppo.entropy_coef, 0.0, 1000.0,
                 "Weight of the entropy bonus"),
          number("hidden", &C::hidden, ppo.hidden, 1, 65536,
                 "Width of the two hidden layers of actor and critic"),
          number("eval-episodes", &C::eval_episodes, 8, 1, 10000,
                 "Greedy evaluation episodes before and after training (fixed initial states)"),
          number("checkpoint-every", &C::checkpoint_every, 10, 1, 1000000,
                 "PPO updates between two checkpoints (OUT/checkpoint; one at the end too)"),
          flag("resume", &C::resume, false,
               "Go on from OUT/checkpoint until --env-steps (same settings)"),
      },
  });
}

/// One subcommand's share of the table, and the options it gives another default.
struct CommandOptions {
  std::string command;
  std::vector<std::string> names;
  options::OptionTable<PolicyConfig> own_defaults;
};

std::vector<CommandOptions> build_commands() {
  using options::number;
  return {
      {"train",
       {"data",       "out",          "labels",    "encoder",        "subgoal-encoder",
        "steps",      "batch-size",   "lr",        "weight-decay",   "max-grad-norm",
        "seed",       "drop-idle",    "input-dim", "proprio-ignore", "grasp-weight",
        "grasp-lead", "min-interval", "gamma",     "window",         "normalize",
        "threads",    "quiet"},
       {}},
      {"evaluate",
       {"model", "data", "goals", "encoder", "subgoal-encoder", "rollouts", "start", "seed",
        "max-steps", "min-interval", "gamma", "window", "normalize", "epsilon", "delta", "threads",
        "json", "quiet"},
       // Initial states far from the seeds `uvd-sim generate` starts demonstrations from.
       {number("seed", &C::seed, std::uint64_t{1000000}, 0, kMaxSeed,
               "Initial state of the first rollout (then +1 each)")}},
      {"table",
       {"out",        "tasks",           "methods",        "partitions",
        "held-out",   "demos-per-order", "rollouts",       "new-start-rollouts",
        "encoder",    "subgoal-encoder", "width",          "height",
        "timing",     "dart-noise",      "steps",          "batch-size",
        "lr",         "weight-decay",    "max-grad-norm",  "seed",
        "drop-idle",  "input-dim",       "proprio-ignore", "grasp-weight",
        "grasp-lead", "min-interval",    "gamma",          "window",
        "normalize",  "max-steps",       "epsilon",        "delta",
        "threads",    "quiet",           "cell",           "summarize",
        "list-cells"},
       // The configuration of the README's table. The policy's recipe is the one the ablation
       // of docs/results.md found on one order's validation demos (never a held-out order):
       // idle steps left out, a 64-d principal-component input (a step ~6x cheaper), more
       // demonstrations, DART, no end-effector velocity in the input (the paper's
       // proprioception is positions only), grasp frames drawn 20x as often and the relay's
       // budget tolerance 1 step instead of uvdd's 3. lr 1e-3 (above the paper's 3e-4: our
       // schedule is ~50x shorter) and regular timing were chosen on the light-switch task
       // alone. 4500 steps: as long as the rollouts of the cell before take (they overlap).
       // 96 x 96 frames suffice for the 32 x 32 pixel encoder; regular demos of 4 subtasks take
       // ~190 steps, so 400 is twice that.
       {number("rollouts", &C::rollouts, 3, 1, 899,
               "Rollouts per order (authors' protocol: each from one of the order's first "
               "demonstrations' initial state, following its subgoals; <= --demos-per-order)"),
        number("demos-per-order", &C::demos_per_order, 10, 1, 899,
               "Demonstrations recorded per order (those of training orders are trained on)"),
        number("steps", &C::steps, 4500, 1, 10000000, "Optimiser steps per model"),
        number("batch-size", &C::batch_size, 256, 2, 65536, kBatchSizeDoc),
        number("lr", &C::learning_rate, 1e-3, 1e-12, 10.0, kLearningRateDoc),
        number("drop-idle", &C::drop_idle, 0.001, 0.0, 1.0, kDropIdleDoc),
        number("input-dim", &C::input_dim, 64, 0, 65536, kInputDimDoc),
        options::text("proprio-ignore", &C::proprio_ignore, "ee_vx,ee_vy,ee_vz", "entries",
                      kProprioIgnoreDoc),
        number("grasp-weight", &C::grasp_weight, 20, 1, 10000, kGraspWeightDoc),
        number("grasp-lead", &C::grasp_lead, 0, 0, 100, kGraspLeadDoc),
        number("delta", &C::delta, 1, 0, 1000000, kDeltaDoc),
        number("width", &C::width, 96, 16, 1024, "Camera image width (pixels)"),
        number("height", &C::height, 96, 16, 1024, "Camera image height (pixels)"),
        options::choice("timing", &C::timing, "regular", {"human", "regular"},
                        "Demonstrator timing: human (speed per movement, pauses) or regular"),
        number("max-steps", &C::max_steps, 400, 1, 100000,
               "Step limit per rollout (regular demos of 4 subtasks take ~190, human 260-530)")}},
      {"run",
       {"model", "stream", "encoder", "lcm-url", "prefix", "threads", "goal-timeout-ms",
        "max-actions", "quiet"},
       {}},
      {"rl",
       {"task-demo",
        "out",
        "reward",
        "encoder",
        "tasks",
        "envs",
        "env-threads",
        "env-steps",
        "max-steps",
        "width",
        "height",
        "rollout-steps",
        "epochs",
        "minibatches",
        "lr",
        "discount",
        "gae-lambda",
        "clip",
        "value-coef",
        "entropy-coef",
        "max-grad-norm",
        "hidden",
        "epsilon",
        "min-interval",
        "gamma",
        "window",
        "normalize",
        "seed",
        "eval-episodes",
        "checkpoint-every",
        "resume",
        "reward-source",
        "reward-trace",
        "lcm-url",
        "prefix",
        "stream",
        "goal-timeout-ms",
        "threads",
        "quiet"},
       // PPO's usual continuous-control settings (CleanRL); small frames: the pixel encoder
       // sees 32 x 32 of them.
       {options::text("out", &C::out, "", "folder",
                      "Run folder to write: checkpoint/ (agent.pt, progress.json), curves.png, "
                      "card.json"),
        number("lr", &C::learning_rate, PpoParams{}.learning_rate, 1e-12, 10.0,
               "Initial Adam learning rate (linear decay to 0 over --env-steps)"),
        number("max-grad-norm", &C::max_grad_norm, PpoParams{}.max_grad_norm, 1e-12, 1e12,
               "Gradient norm clipping"),
        number("width", &C::width, 64, 16, 1024, "Camera image width (pixels)"),
        number("height", &C::height, 64, 16, 1024, "Camera image height (pixels)"),
        number("max-steps", &C::max_steps, 100, 1, 100000, "Control steps per episode"),
        options::text("tasks", &C::tasks, "", "subtask names",
                      "Subtasks whose completion is reported, ground truth never rewarded "
                      "(empty = the task demo's order)"),
        number("epsilon", &C::epsilon, RewardParams{}.epsilon, 1e-9, 10.0,
               "Reward: normalised distance under which a subgoal counts as reached (bonus; the "
               "next subgoal follows)"),
        number("seed", &C::seed, std::uint64_t{0}, 0, kMaxSeed,
               "Seed (weights, sampling, the training episodes' initial states)"),
        options::text("stream", &C::stream, "rl", "stream id",
                      "--reward-source bus: environment i streams as STREAM-i"),
        // The networks are small: a second thread gains little, and on a shared machine
        // libtorch's threads wait for each other (measured: docs/rl.md#speed).
        number("threads", &C::threads, 1, 0, 256, "Torch threads (0 = libtorch's default)")}},
  };
}

}  // namespace

const options::OptionTable<PolicyConfig>& policy_option_table() {
  static const options::OptionTable<PolicyConfig> table = build_table();
  return table;
}

options::OptionTable<PolicyConfig> policy_command_options(const std::string& command) {
  static const std::vector<CommandOptions> commands = build_commands();
  for (const CommandOptions& c : commands) {
    if (c.command != command) continue;
    options::OptionTable<PolicyConfig> table;
    for (const std::string& name : c.names) {
      bool own = false;
      for (const auto& option : c.own_defaults) {
        if (option.name == name) {
          table.push_back(option);
          own = true;
        }
      }
      if (!own) table.push_back(options::find_option(policy_option_table(), name));
    }
    return table;
  }
  throw std::logic_error("uvd-policy: no command '" + command + "'");
}

DecomposeParams decompose_params(const PolicyConfig& config) {
  return options::decompose_params(config, kDecomposeFields);
}

TrainOptions train_options(const PolicyConfig& config) {
  TrainOptions train;
  train.steps = config.steps;
  train.batch_size = config.batch_size;
  train.learning_rate = config.learning_rate;
  train.weight_decay = config.weight_decay;
  train.max_grad_norm = config.max_grad_norm;
  train.seed = config.seed;
  train.drop_idle = config.drop_idle;
  train.input_dim = config.input_dim;
  train.grasp_weight = config.grasp_weight;
  train.grasp_lead = config.grasp_lead;
  return train;
}

PpoParams ppo_params(const PolicyConfig& config) {
  PpoParams ppo;
  ppo.learning_rate = config.learning_rate;
  ppo.discount = config.discount;
  ppo.gae_lambda = config.gae_lambda;
  ppo.clip = config.clip;
  ppo.epochs = config.epochs;
  ppo.minibatches = config.minibatches;
  ppo.value_coef = config.value_coef;
  ppo.entropy_coef = config.entropy_coef;
  ppo.max_grad_norm = config.max_grad_norm;
  ppo.hidden = config.hidden;
  ppo.rollout_steps = config.rollout_steps;
  return ppo;
}

RelayParams relay_params(const PolicyConfig& config) {
  RelayParams relay;
  relay.epsilon = config.epsilon;
  relay.delta = config.delta;
  return relay;
}

void require(const std::string& value, const std::string& name) {
  if (value.empty()) throw std::invalid_argument("--" + name + ": required");
}

void add_policy_options(CLI::App& app, const std::string& command,
                        void (*run)(const PolicyConfig&)) {
  const options::OptionTable<PolicyConfig> table = policy_command_options(command);
  auto config = std::make_shared<PolicyConfig>(options::default_config(table));
  CLI::App* cmd = &app;
  options::add_options(*cmd, *config, table);
  options::add_config_file_options(*cmd);
  cmd->callback([cmd, config, table, command, run] {
    options::apply_config_file(*cmd);
    if (options::print_config_requested(*cmd)) {
      std::cout << options::format_config("uvd-policy " + command, table, *config);
    } else {
      run(*config);
    }
  });
}

void add_policy_command(CLI::App& app, const std::string& command, const std::string& description,
                        void (*run)(const PolicyConfig&)) {
  add_policy_options(*app.add_subcommand(command, description), command, run);
}

}  // namespace uvd::policy
