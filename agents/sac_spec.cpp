// agents/sac_spec.cpp — SAC's parameter table and registration, the torch-free half of sac.cpp
// (CleanRL's and Stable-Baselines3's defaults; options.h SACOptions says which is whose).
#include "agents/algorithm.h"

namespace infobot::agents {

namespace {
AlgorithmSpec Spec() {
  const SACOptions d;
  AlgorithmSpec s;
  s.name = "sac";
  s.doc = "soft actor-critic: tanh-Gaussian actor, twin Q critics with Polyak targets, learned temperature, replay";
  s.continuous_only = true;
  s.empty_actor = false;  // the actor's trunk feeds the mean and log-std layers
  s.bonus = false;  // no exploration bonus in the replay loop yet
  s.bodies = {"mlp"};
  // SAC's usual networks (CleanRL, Stable-Baselines3): 256-256 for the actor and each critic;
  // plain SAC unless the file asks for the bottleneck ("kl": InfoBot-SAC).
  s.network.actor_hidden = {256, 256};
  s.network.critic_hidden = {256, 256};
  s.network.bottleneck = "none";
  s.options.Float("gamma", d.gamma, 0.0, 1.0, "discount factor")
      .Float("beta", d.beta, 0.0, 100.0, "weight of the actor's bottleneck KL (network.bottleneck \"kl\")")
      .Float("beta_warmup", d.beta_warmup, 0.0, 1.0,
             "fraction of the budget over which beta rises linearly from 0 (0: beta from the start)")
      .Float("lr", d.lr, 1e-8, 1.0, "Adam learning rate of the actor and the temperature")
      .Float("q_lr", d.q_lr, 1e-8, 1.0, "Adam learning rate of the critics (CleanRL: 1e-3)")
      .Float("tau", d.tau, 0.0, 1.0, "Polyak factor of the target critics")
      .Int("batch_size", d.batch_size, 1, 1 << 20, "transitions per gradient step")
      .Int("buffer_size", d.buffer_size, 1, int64_t{1} << 31, "replay capacity in transitions")
      .Int("learning_starts", d.learning_starts, 0, int64_t{1} << 40,
           "env steps of uniform random actions before the first gradient step")
      .Float("updates_per_step", d.updates_per_step, 1e-6, 1000.0, "gradient steps per env step")
      .Int("policy_frequency", d.policy_frequency, 1, 1000, "actor and temperature steps every this many critic steps")
      .Int("target_frequency", d.target_frequency, 1, 1000, "Polyak updates every this many critic steps")
      .Bool("autotune", d.autotune, "learn the temperature towards the target entropy -|A| (from alpha = 1)")
      .Float("alpha", d.alpha, 0.0, 100.0, "the fixed temperature when autotune is false")
      .Bool("save_replay", d.save_replay,
            "checkpoints hold the replay buffer (false: smaller files, a resumed run refills it and diverges)")
      .Int("episode_window", d.episode_window, 1, 100000, "episodes averaged in the reported statistics");
  return s;
}
}  // namespace

INFOBOT_REGISTER_ALGORITHM(kSACSpec, Spec());

SACOptions SACOptions::From(const scenarios::Params& p, uint64_t seed) {
  SACOptions o;
  o.seed = seed;
  o.gamma = p.Float("gamma");
  o.beta = p.Float("beta");
  o.beta_warmup = p.Float("beta_warmup");
  o.lr = p.Float("lr");
  o.q_lr = p.Float("q_lr");
  o.tau = p.Float("tau");
  o.batch_size = static_cast<int>(p.Int("batch_size"));
  o.buffer_size = p.Int("buffer_size");
  o.learning_starts = p.Int("learning_starts");
  o.updates_per_step = p.Float("updates_per_step");
  o.policy_frequency = static_cast<int>(p.Int("policy_frequency"));
  o.target_frequency = static_cast<int>(p.Int("target_frequency"));
  o.autotune = p.Bool("autotune");
  o.alpha = p.Float("alpha");
  o.save_replay = p.Bool("save_replay");
  o.episode_window = static_cast<int>(p.Int("episode_window"));
  return o;
}

}  // namespace infobot::agents
