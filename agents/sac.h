// agents/sac.h — soft actor-critic (Haarnoja et al. 2018, the automatic-temperature version), in
// CleanRL's shape: the whole algorithm is Update() and GradientStep() in sac.cpp; the networks
// are sac_networks.h's, the replay buffer replay.h's, checkpoints and evaluation sac_state.cpp.
//
// One Update() is one step of every env row, then updates_per_step gradient steps per env step
// (fractions carry over), once learning_starts env steps of uniform random actions have filled
// the buffer. A gradient step (CleanRL's order):
//   critic  y = r - beta KL(s, g) + gamma (1 - terminated) (min_k Q'_k(s', g, a') - alpha log pi(a'|s', g)),
//           a' ~ pi(.|s', g); loss = sum_k mean (Q_k(s, g, a) - y)^2; Adam
//   actor   every policy_frequency critic steps, policy_frequency times:
//           loss = mean(alpha log pi(a~|s, g) - min_k Q_k(s, g, a~)) + beta mean KL(s, g), a~ ~ pi;
//           the critics' weights are constants there (no gradient reaches them); Adam
//   alpha   with autotune, after each actor step: loss = -mean(log_alpha (log pi(a~) - |A|)) with
//           the actor step's log pi detached (Stable-Baselines3's form; CleanRL draws a second
//           sample), so alpha rises while the entropy is below |A|'s target -|A| and falls above
//   target  every target_frequency critic steps: theta' <- (1 - tau) theta' + tau theta
// Time-limit ends (truncated, not terminated) bootstrap from the final observation (replay.h).
// The InfoBot form (network.bottleneck "kl", beta > 0): the actor reads [s, z] with
// z ~ p(z|s, g); beta KL(p(z|s,g) || q(z|s)) is subtracted from the reward the critics learn (the
// KL of the state under the current encoder, as the on-policy trainers' modified reward) and
// added to the actor's loss. The critics read [s, g, a], never z.
// With agent.goal (goal_provider.h) the goal is the value-buffer state; its value is the critics'
// min_k Q_k(s, g, tanh-mean action), the soft value's deterministic estimate.
//
// Checkpoints hold the actor, the critics and their targets, the three optimisers, log alpha,
// the generator, the counters (with the fraction of a gradient step owed), the environments, the
// observation, the episode window, the goal provider and, unless save_replay is false, the replay
// buffer. Without it a resumed run starts with an empty buffer, takes no gradient step until it
// holds learning_starts transitions again (acting with its policy meanwhile) and so does not
// continue the original trajectory; with it, a resumed run continues it exactly.
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <string>

#include "agents/agent.h"
#include "agents/goal_provider.h"
#include "agents/options.h"
#include "agents/replay.h"
#include "agents/sac_networks.h"

namespace infobot::agents {

class SAC : public Agent {
 public:
  // The scenario must have one box action space with finite bounds and no discrete components
  // (ConfigError otherwise). The networks' initial weights come from LibTorch's generator seeded
  // with options.seed. `state_goal`: the goal channel is a state (agent.goal's provider, set next).
  SAC(scenarios::VectorEnv& env, const NetworkOptions& network, const SACOptions& options, bool state_goal = false);

  std::string algorithm() const override { return "sac"; }
  UpdateStats Update() override;
  int64_t env_steps() const override { return env_steps_; }
  int64_t updates() const override { return updates_; }
  const std::deque<EpisodeRecord>& episodes() const override { return episode_log_; }
  void SaveCheckpoint(const std::string& path) const override;
  void LoadCheckpoint(const std::string& path) override;
  EvalResult Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const override;

  // The value-buffer goal (agent.goal); the networks must then be built for it (the factory does:
  // goal = a state). Before the first update.
  void SetGoalProvider(std::shared_ptr<ValueBufferGoal> provider) override;
  void SetBudget(int64_t env_steps) override { options_.budget = env_steps; }
  // beta on its schedule at the current env step (options.h ScheduledBeta).
  double Beta() const { return ScheduledBeta(options_.beta, options_.beta_warmup, options_.budget, env_steps_); }

  // The pieces of a gradient step, with their noise explicit (tests hold them to hand
  // computations). eps_z: the bottleneck's noise [B, Z] (undefined without a bottleneck).
  torch::Tensor CriticTarget(const ReplayBatch& b, const torch::Tensor& eps_z, const torch::Tensor& eps_a);
  torch::Tensor CriticLoss(const ReplayBatch& b, const torch::Tensor& y);
  // The actor's loss; *log_prob gets the sample's log-probabilities (for the temperature's step).
  torch::Tensor ActorLoss(const ReplayBatch& b, const torch::Tensor& eps_z, const torch::Tensor& eps_a,
                          torch::Tensor* log_prob, torch::Tensor* kl);
  torch::Tensor AlphaLoss(const torch::Tensor& log_prob) const;
  // One gradient step on a batch drawn from the buffer (the loop's; public for tests): adds its
  // critic loss and the sums of its actor steps' statistics to *stats; returns the actor steps
  // taken (0, or policy_frequency).
  int GradientStep(UpdateStats* stats);

  SACActor actor() const { return actor_; }
  TwinQ critic() const { return critic_; }
  TwinQ target() const { return target_; }
  double alpha() const { return alpha_; }
  torch::Tensor log_alpha() const { return log_alpha_; }
  double target_entropy() const { return target_entropy_; }
  const ReplayBuffer& replay() const { return replay_; }
  int64_t gradient_steps() const { return gradient_steps_; }

 private:
  torch::Tensor Input(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& action) const;
  torch::Tensor NoiseZ(int64_t rows);
  torch::Tensor RandomActions(int64_t rows);
  torch::Tensor CurrentGoal() const;
  void RefreshGoal();
  Json Metadata() const;
  void OptimiserStep(torch::optim::Optimizer& opt, const torch::Tensor& loss, const char* term);

  scenarios::VectorEnv& env_;
  EnvTensors io_;
  NetworkOptions network_;
  SACOptions options_;
  int D_ = 0, G_ = 0, A_ = 0;
  float low_ = -1, high_ = 1;
  SACActor actor_{nullptr};
  TwinQ critic_{nullptr}, target_{nullptr};
  torch::Tensor actor_params_, actor_grads_, critic_params_, critic_grads_, target_params_, target_grads_;
  torch::Tensor log_alpha_;  // [1]
  std::unique_ptr<torch::optim::Adam> actor_opt_, critic_opt_, alpha_opt_;
  double alpha_ = 1.0, target_entropy_ = 0.0;
  ReplayBuffer replay_;
  std::shared_ptr<ValueBufferGoal> goal_provider_;
  at::Generator gen_;
  torch::Tensor obs_, goal_;  // the current observation [N, D] and goal rows [N, G]
  int64_t env_steps_ = 0, updates_ = 0, episodes_ = 0, gradient_steps_ = 0;
  double owed_ = 0;  // gradient steps due but not yet taken (updates_per_step's fractions)
  int64_t learning_resumes_ = 0;  // no gradient step before this env step (a resume without replay)
  std::deque<EpisodeRecord> episode_log_;
  std::array<double, 3> last_actor_{};  // the last actor statistics (policy loss, entropy, KL)
};

}  // namespace infobot::agents
