// agents/options.h — the learning core's configuration as plain data, with strict JSON readers.
// No LibTorch here: the experiment loader validates an agent block without compiling a torch
// header, and the trainers (a2c.h, ppo.h, reinforce.h) read these structs.
//
// JSON (the "agent" object of an experiment file; every key optional, unknown keys are errors):
//   {"algorithm": "a2c",                                   a registered algorithm (algorithm.h)
//    "network": {NetworkOptions},                          see NetworkOptions below
//    "options": {...},                                     the algorithm's parameter table (its *_spec.cpp)
//    "bonus":   {"type": "none" | "count" | "infobot" | "icm" | "rnd" | "vime", ...}
//                                                          the type's parameter table (explore/bonus_specs.cpp)
//    "comm":    {"mode": "on" | "off" | "gate", "tau": 0.05},
//    "goal":    {"type": "none" | "high_value" | "low_value", "buffer": 20000, "refresh": 10000}}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/json_reader.h"
#include "scenarios/params.h"

namespace infobot::agents {

// One convolution of the cnn body (torch::nn::Conv2d: square kernel, zero padding, ReLU after it).
// JSON: {"channels": 16, "kernel": 3, "stride": 1, "padding": 0}.
struct ConvOptions {
  int channels = 16, kernel = 3, stride = 1, padding = 0;
  bool operator==(const ConvOptions& o) const {
    return channels == o.channels && kernel == o.kernel && stride == o.stride && padding == o.padding;
  }
};

struct NetworkOptions {
  std::string body = "mlp";                   // "mlp" | "cnn" | "gru"
  int feature_dim = 128;                      // cnn / gru feature size
  // The cnn body's convolutions, in order, then a feature_dim ReLU layer. The default (two 2x2
  // convolutions, 16 and 32 channels) keeps a 7x7 MiniGrid view's detail; MinAtar's network is
  // [{"channels": 16, "kernel": 3}] with feature_dim 128 (docs/algorithms.md#networks-agentnetwork).
  std::vector<ConvOptions> conv{{16, 2, 1, 0}, {32, 2, 1, 0}};
  // Hidden layers (tanh). Empty ([]): the heads read the input directly (MinAtar's network has
  // its policy and value layers on the 128 features); SAC's actor needs at least one layer.
  std::vector<int> actor_hidden{128, 128};    // the paper's actor
  std::vector<int> critic_hidden{128, 128, 128};  // the paper's critic
  std::string bottleneck = "kl";              // "kl" | "none"
  int z_dim = 16;
  std::vector<int> encoder_hidden{64};        // see BottleneckOptions::hidden
  std::string prior = "normal";               // "normal" | "learned"
  double init_log_std = 0.0;                  // Gaussian head
  // "local": the critic reads the agent's own [h, g]. "central" (multi-agent, parameter sharing):
  // it reads every agent's [h, g] of the same instance, its own first and then the others in index
  // order — a centralised critic for the shared reward (the MADDPG / MAPPO habit; execution stays
  // decentralised, the actor never sees the others). Same as "local" with one agent.
  std::string critic = "local";
  // The instruction encoder, used only where the scenario's goal is an instruction
  // (AgentSpec::goal_vocabulary; agents/instruction.h): "lstm" (word embeddings, then an LSTM whose
  // state after the last word is g) or "bow" (the embeddings' mean, then a tanh layer); g has
  // instruction_hidden values. Janner et al.'s text model: 15-wide embeddings, a 30-wide LSTM.
  // ToJson writes these three keys only where they differ from the defaults (older configs and
  // checkpoints then read as before), so a resolved config shows "lstm", 16, 32 by omission.
  std::string instruction = "lstm";
  int instruction_embed = 16;
  int instruction_hidden = 32;

  Json ToJson() const;
  // Strict (ConfigError); keys left out take `defaults`' values (the algorithm's, algorithm.h).
  static NetworkOptions FromJson(const Json& j, const std::string& path, const NetworkOptions& defaults);
  static NetworkOptions FromJson(const Json& j, const std::string& path);  // the defaults above
};

// beta's weight at `env_steps`: beta itself, or with `warmup` (a fraction of the run's budget
// `budget` env steps) beta * min(1, env_steps / (warmup * budget)), a linear rise from 0.
double ScheduledBeta(double beta, double warmup, int64_t budget, int64_t env_steps);

struct CommonOptions {
  uint64_t seed = 0;
  double gamma = 0.99;
  double beta = 0.01;          // KL weight (0: the paper's beta = 0 ablation)
  double beta_warmup = 0.0;    // the fraction of the budget over which beta rises from 0 (0: constant)
  int64_t budget = 0;          // the run's budget.env_steps (Agent::SetBudget), what beta_warmup is a fraction of
  double entropy_coef = 0.01;
  double value_coef = 0.5;
  double max_grad_norm = 0.5;
  double lr = 7e-4;
  int episode_window = 100;    // episodes averaged in the reported statistics
};

// A2C (pytorch-a2c-ppo-acktr's defaults): n-step 5, RMSProp lr 7e-4 (alpha 0.99, eps 1e-5).
struct A2COptions {
  CommonOptions common;
  int n_steps = 5;
  double rms_alpha = 0.99;
  double rms_eps = 1e-5;
  static A2COptions From(const scenarios::Params& options, uint64_t seed);  // a2c_spec.cpp
};

// PPO (clipped, GAE, Adam; the MuJoCo defaults of the PPO paper / Stable-Baselines3).
struct PPOOptions {
  CommonOptions common = [] {
    CommonOptions c;
    c.lr = 3e-4;
    c.entropy_coef = 0.0;
    return c;
  }();
  int n_steps = 2048;      // per env row
  int epochs = 10;
  int minibatches = 32;
  double clip = 0.2;
  double gae_lambda = 0.95;
  double adam_eps = 1e-5;
  // The MuJoCo settings of pytorch-a2c-ppo-acktr and CleanRL (off by default so that earlier
  // presets reproduce; the control presets turn them on):
  bool normalize_obs = false;     // running mean/std of observations, clipped to +-10 (frozen in evaluation)
  bool normalize_reward = false;  // rewards over the running std of discounted returns, clipped to +-10
  bool clip_value = false;        // the value loss clipped around the rollout's values by `clip`
  int64_t lr_anneal_steps = 0;    // linear decay of lr to 0 over this many env steps (0: constant)
  static PPOOptions From(const scenarios::Params& options, uint64_t seed);  // ppo_spec.cpp
};

// REINFORCE with the paper's update (complete episodes; Adam lr 1e-3).
struct ReinforceOptions {
  CommonOptions common = [] {
    CommonOptions c;
    c.lr = 1e-3;
    return c;
  }();
  bool value_baseline = true;
  static ReinforceOptions From(const scenarios::Params& options, uint64_t seed);  // reinforce_spec.cpp
};

// SAC (Haarnoja et al. 2018, automatic temperature), with CleanRL's and Stable-Baselines3's
// defaults: replay 10^6, batch 256, Adam 3e-4 for the actor, the twin critic and the temperature
// (Stable-Baselines3; CleanRL's critics use 1e-3, q_lr),
// tau 0.005, 5,000 uniform random steps first, one gradient step per env step, the temperature
// learned towards the target entropy -|A| from alpha = 1. The networks are agent.network's
// actor_hidden and critic_hidden (256-256 by default for this algorithm, algorithm.h
// AlgorithmSpec::network); the InfoBot form is network.bottleneck "kl" with beta > 0.
struct SACOptions {
  uint64_t seed = 0;
  double gamma = 0.99;
  double beta = 0.01;              // weight of the actor's bottleneck KL (network.bottleneck "kl")
  double beta_warmup = 0.0;        // as CommonOptions::beta_warmup
  int64_t budget = 0;              // as CommonOptions::budget
  double lr = 3e-4;                // Adam, for the actor and the temperature
  double q_lr = 3e-4;              // Adam, for the critics (Stable-Baselines3: 3e-4; CleanRL: 1e-3)
  double tau = 0.005;              // Polyak factor of the target critics
  int batch_size = 256;
  int64_t buffer_size = 1000000;   // transitions
  int64_t learning_starts = 5000;  // env steps of uniform random actions before the first update
  double updates_per_step = 1.0;   // gradient steps per env step
  int policy_frequency = 1;        // actor and temperature steps every this many critic steps (CleanRL: 2)
  int target_frequency = 1;        // Polyak updates every this many critic steps
  bool autotune = true;            // learn alpha towards the target entropy -|A|, from alpha = 1
  double alpha = 0.2;              // the fixed temperature when autotune is false
  bool save_replay = true;         // checkpoints hold the replay buffer (see sac.h)
  int episode_window = 100;
  static SACOptions From(const scenarios::Params& options, uint64_t seed);  // sac_spec.cpp
};

// agent.goal: a goal for scenarios that have none (agents/goal_provider.h). "high_value": the
// state of highest value under the current critic among the last `buffer` states seen (Goyal et
// al.'s recall traces); "low_value": the lowest (the paper's ablation); "none": off. Re-selected
// every `refresh` env steps.
struct GoalOptions {
  std::string type = "none";  // "none" | "high_value" | "low_value"
  int64_t buffer = 20000;
  int64_t refresh = 10000;
  bool enabled() const { return type != "none"; }
};

// agent.bonus: the type and its parameter table resolved (explore/bonus_specs.h; empty for "none").
struct BonusOptions {
  std::string type = "none";  // "none" | a BonusSpecs() name
  scenarios::Params params;
  bool enabled() const { return type != "none"; }
};

// Communication (particle scenarios): "on" delivers every message; "off" withholds all of them (the
// environment's delivery mask is zero: messages read as zeros, the no-communication setting);
// "gate" delivers a message only when it moves the listener's action distribution by more than
// `tau` nats over the habit (comm/gate.h; A2C). The cost beta weighs is the bottleneck's KL on z,
// KL(p(z|s,m) || q(z|s)); the action-space KL(pi(.|s,m) || pi_0(.|s)) is measured (message_kl).
struct CommOptions {
  std::string mode = "on";  // "on" | "off" | "gate"
  double tau = 0.05;
  // Positive signalling (Eccles et al. 2019), A2C only: the loss subtracts signal_coef times
  // H(mean utterance distribution over the batch) - mean H(utterance distribution), an estimate of
  // I(utterance; state) that rewards utterances which differ between states and are confident in
  // each. 0 (default) leaves training as in the paper.
  double signal_coef = 0.0;
  // A2C only: let the listeners' losses reach the speakers' utterance heads through the messages,
  // with the straight-through estimator (the listener still reads the one-hot symbol that was
  // delivered; the gradient flows into the speaker's utterance probabilities, as a Gumbel-softmax
  // straight-through channel or DIAL does). Needs messages on the goal channel.
  bool differentiable = false;
  // A2C only: Mordatch & Abbeel's auxiliary goal prediction. A linear head reads each received
  // message and predicts its speaker's private goal (the scenario's labels); the loss adds
  // predict_goal times its cross-entropy, computed on straight-through messages so that it also
  // trains the speakers to name their goal (comm/losses.h). 0 (default): off.
  double predict_goal = 0.0;
  // Schedules, as fractions of the run's budget (budget.env_steps), so that communication can
  // start before it is priced: with the gate, every present message is delivered for the first
  // gate_warmup of the budget; tau rises linearly from 0 to tau over the first tau_warmup (after
  // the gate's warm-up). 0 (default): the gate from the start, at tau.
  double gate_warmup = 0.0;
  double tau_warmup = 0.0;
  // What beta prices (A2C): "latent", the bottleneck's KL(p(z|s,m) || q(z|s)) as everywhere else;
  // "action", the paper's cost on actions, KL(pi(a|s,m) || pi_0(a|s)) per listener and step,
  // pi_0 the habit (the same policy with every message withheld, detached): beta times it is
  // subtracted from the reward and added to the loss, and the bottleneck's KL is not priced.
  std::string kl_cost = "latent";
  // The habit pi_0(a|s) that the action cost, the gate and the message_kl metric compare with (A2C):
  // "withheld", the same policy with every message withheld; "learned", a separate network on the
  // observation (2 x 64 tanh, discrete actions only) trained by distillation, KL(pi(.|s,m) || pi_0)
  // with the policy side detached, towards E_m[pi(a|s,m)], the paper's marginal policy.
  std::string habit = "withheld";
};

// The "agent" block of an experiment file.
struct AgentConfig {
  std::string algorithm = "a2c";
  NetworkOptions network;
  // The algorithm's options, resolved against its parameter table (every key present; empty for
  // an algorithm whose table is empty, as random's).
  scenarios::Params options;
  BonusOptions bonus;
  CommOptions comm;
  GoalOptions goal;
  // The raw-buffer kernels for the mlp body (agents/kernels/: PolicyImpl::Infer and A2C's kernel
  // backend, a2c.h): the same networks and losses without LibTorch's per-operator
  // overhead, several times faster. false runs LibTorch throughout: for ruling these paths out when
  // a result looks wrong. The two draw their random numbers differently, so a seed gives another
  // trajectory on each.
  bool fast = true;
  // The kernels' matrix-product backend (agents/kernels/gemm.h: "libxsmm", "openblas", "blis",
  // "eigen"; docs/algorithms.md). Used where the kernels run (fast); LibTorch's own operators
  // always call the system BLAS. Backends round differently, so each gives its own trajectory.
  std::string matmul = "libxsmm";

  // The resolved block: every default filled in, only the chosen algorithm's options.
  Json ToJson() const;
  // `path` is the block's JSON pointer ("/agent"). The seed is not read here (the run's seed is).
  static AgentConfig FromJson(const Json& j, const std::string& path);
};

}  // namespace infobot::agents
