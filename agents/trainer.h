// agents/trainer.h — what the trainers (a2c.cpp, ppo.cpp, reinforce.cpp) share: the episode log,
// the exploration bonus (explore/bonus.h), the goal filter and provider, the NaN guard, and
// checkpoints (checkpoint.cpp). Each algorithm's loop lives in its own file. Rows are
// instance-major, agent-minor (env_tensors.h: parameter sharing across agents).
//
// The objective of every trainer is the InfoBot one, E[r - beta * KL(p(z|s,g) || q(z|s))]:
// the per-step KL (detached) is subtracted from the reward that enters the returns, and beta * KL
// is also minimised directly. The paper prints "+beta * KL" in its modified reward; the objective
// it derives has "-", which is what we implement. beta = 0 keeps the architecture and drops the KL.
#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "agents/pch.h"
#include "agents/agent.h"
#include "agents/env_tensors.h"
#include "agents/explore/bonus.h"
#include "agents/goal_filter.h"
#include "agents/goal_provider.h"
#include "agents/policy.h"
#include "agents/update_extension.h"

namespace infobot::agents {

// The on-policy actor-critic learners' shared state and services (one policy with a V(s, g)
// critic, one optimiser over a flat parameter buffer); a2c.cpp, ppo.cpp and reinforce.cpp derive
// from it. Update() is one rollout and one update, the loop of the algorithm's file.
class Trainer : public Agent {
 public:
  Trainer(scenarios::VectorEnv& env, Policy policy, const CommonOptions& common);

  void SetBonus(std::shared_ptr<Bonus> bonus) { bonus_ = std::move(bonus); }
  // A2C only (the other trainers refuse a filter): see GoalFilter.
  void SetGoalFilter(std::shared_ptr<GoalFilter> filter);
  // An extension of the update (comm/losses.h: the communication losses); A2C only (the other
  // trainers refuse one), before the first update.
  void SetExtension(std::shared_ptr<UpdateExtension> extension);
  // Connects `filter` (an evaluation's gate, say) to the extension, as the trainer's own filter is.
  void ConnectFilter(GoalFilter& filter) const {
    if (extension_) extension_->ConnectFilter(filter);
  }
  // Registers `head` in the policy under `name` (saved with it, trained by the optimiser; the
  // acting network never reads it): an extension's own parameters. Before the first update.
  void AddHead(const std::string& name, std::shared_ptr<torch::nn::Module> head);
  const scenarios::ScenarioInfo& info() const { return env_.info(); }
  // Replaces the scenario's goal channel by the value-buffer goal, re-selected on the provider's
  // schedule from the states seen (the policy must use StateGoalShape()). Before the first update;
  // the provider's state is saved in checkpoints and its choice reported (goal_value, goal_age).
  void SetGoalProvider(std::shared_ptr<ValueBufferGoal> provider) override;
  const std::shared_ptr<ValueBufferGoal>& goal_provider() const { return goal_provider_; }
  Policy policy() const { return policy_; }
  int64_t env_steps() const override { return env_steps_; }
  int64_t updates() const override { return updates_; }
  const std::deque<EpisodeRecord>& episodes() const override { return episode_log_; }

  // Atomic (temporary file + rename). Holds the network, optimiser, generator, counters, the
  // environments' state and the bonus's, so a loaded checkpoint continues with the exact same next
  // update (agents/checkpoint.h lists the entries; defined in checkpoint.cpp).
  void SaveCheckpoint(const std::string& path) const override;
  void LoadCheckpoint(const std::string& path) override;
  // agents::Evaluate on this trainer's policy.
  EvalResult Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const override;
  void SetBudget(int64_t env_steps) override { common_.budget = env_steps; }
  // This update's beta (common_.beta on its schedule at the update's first step, options.h
  // ScheduledBeta): what both the modified reward and the loss weigh the KL by.
  double Beta() const { return ScheduledBeta(common_.beta, common_.beta_warmup, common_.budget, update_start_); }

 protected:
  // Every parameter of the policy is a view into one flat buffer, and every gradient a view into
  // another: the optimiser and the gradient clipping then run a handful of operations on one
  // tensor instead of a few per parameter (LibTorch's per-operation overhead dominates networks
  // this small). Algorithms build their optimiser over OptimizerParams(). Called by the
  // constructor and again after a checkpoint is loaded (loading replaces parameter storage).
  void FlattenParameters();
  std::vector<torch::Tensor> OptimizerParams() const { return {flat_params_}; }

  // An algorithm's own state beyond the shared entries (PPO's reward scaler), saved in the
  // checkpoint's "algorithm_state" sub-archive when HasAlgorithmState(); Load refuses by `file`.
  virtual bool HasAlgorithmState() const { return false; }
  virtual void SaveAlgorithmState(torch::serialize::OutputArchive&) const {}
  virtual void LoadAlgorithmState(torch::serialize::InputArchive&, const std::string& /*file*/) {}

  // Throws RuntimeError naming the term and the update when a loss term is NaN or infinite.
  void CheckFinite(const torch::Tensor& value, const char* term) const;
  // Clips gradients, checks them, steps the optimiser.
  void Step(torch::Tensor loss);
  torch::Tensor Noise(int64_t rows);  // bottleneck noise [rows, z] (undefined without a bottleneck)
  // Samples actions after checking the distribution is finite (a NaN policy names itself).
  void Sample(const PolicyOutput& out, torch::Tensor* discrete, torch::Tensor* continuous);
  UpdateStats Finish(UpdateStats s);  // fills the counters
  Json Metadata() const;
  // The goal rows for the current observation: the scenario's, or the provider's goal repeated.
  torch::Tensor CurrentGoal();
  torch::Tensor CurrentFinalGoal();
  // Adds the current observations to the provider's buffer and refreshes it on schedule.
  void BeginUpdate();
  // The exploration bonus (bonus.h) of the step just taken from `obs` / `goal` (the actions and
  // the successors read from io_): [N]. `reward` [N] is the reward it is added to; `mask` [N] (or
  // undefined: every row) the rows handed to the bonus, the others get 0 and leave its state
  // alone. Both feed the update's statistics (bonus: the mean per step over the rows handed over,
  // divided by T; bonus_share: sum |bonus| / (sum |bonus| + sum |reward|) over the rollout).
  torch::Tensor StepBonus(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& reward,
                          const torch::Tensor& mask, int T, UpdateStats* stats);
  // After the rollout: the bonus's own update, its statistics and bonus_share into `stats`.
  void UpdateBonus(UpdateStats* stats);

  scenarios::VectorEnv& env_;
  EnvTensors io_;
  Policy policy_;
  CommonOptions common_;
  std::unique_ptr<torch::optim::Optimizer> optimizer_;
  at::Generator gen_;
  std::shared_ptr<Bonus> bonus_;
  double bonus_abs_ = 0, reward_abs_ = 0;  // this rollout's sums of |bonus| and |reward| (bonus_share)
  std::shared_ptr<GoalFilter> filter_;
  std::shared_ptr<UpdateExtension> extension_;
  std::vector<std::string> heads_;  // AddHead's names, in the order added (checkpoint metadata)
  // The goal the policy acts on: the filter's output when there is one.
  torch::Tensor Filtered(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                         bool count = true);
  std::shared_ptr<ValueBufferGoal> goal_provider_;
  torch::Tensor obs_, goal_, hidden_;  // the current observation and recurrent state
  torch::Tensor flat_params_, flat_grads_;
  int64_t env_steps_ = 0, updates_ = 0, episodes_ = 0;
  int64_t update_start_ = 0;  // env_steps_ when this update began (BeginUpdate): the schedules' clock
  std::deque<EpisodeRecord> episode_log_;
};

}  // namespace infobot::agents
