// agents/ppo_spec.cpp — PPO's parameter table and registration, the torch-free half of ppo.cpp
// (clipped objective, GAE, Adam; the MuJoCo defaults of the PPO paper / Stable-Baselines3).
#include "agents/algorithm.h"

namespace infobot::agents {

namespace {
AlgorithmSpec Spec() {
  const PPOOptions d;
  AlgorithmSpec s;
  s.name = "ppo";
  s.doc = "proximal policy optimisation: clipped surrogate, GAE, minibatch epochs, Adam";
  // No central critic: PPO's minibatches split the agents of an instance.
  AddCommonOptions(&s.options, d.common);
  s.options.Int("n_steps", d.n_steps, 1, 1000000, "rollout length per env row")
      .Int("epochs", d.epochs, 1, 1000, "passes over each rollout")
      .Int("minibatches", d.minibatches, 1, 100000, "minibatches per epoch")
      .Float("clip", d.clip, 1e-6, 10.0, "probability-ratio clip range")
      .Float("gae_lambda", d.gae_lambda, 0.0, 1.0, "GAE lambda")
      .Float("adam_eps", d.adam_eps, 1e-12, 1.0, "Adam epsilon");
  return s;
}
}  // namespace

INFOBOT_REGISTER_ALGORITHM(kPPOSpec, Spec());

PPOOptions PPOOptions::From(const scenarios::Params& p, uint64_t seed) {
  PPOOptions o;
  o.common = ReadCommonOptions(p, seed);
  o.n_steps = static_cast<int>(p.Int("n_steps"));
  o.epochs = static_cast<int>(p.Int("epochs"));
  o.minibatches = static_cast<int>(p.Int("minibatches"));
  o.clip = p.Float("clip");
  o.gae_lambda = p.Float("gae_lambda");
  o.adam_eps = p.Float("adam_eps");
  return o;
}

}  // namespace infobot::agents
