// runner/checkpoint_play.h — what the commands that play a trained run's checkpoint share
// (checkpoint_tools.cpp: eval, render, heatmap, replay): the run around the checkpoint, loaded,
// with the scenario to play it on, and the trained policy as an ActionSource for one instance.
#pragma once

#include <ATen/CPUGeneratorImpl.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/trainer.h"
#include "runner/experiment.h"
#include "runner/render_run.h"
#include "scenarios/vector_env.h"

namespace infobot::runner {

// A trained run around `checkpoint`, and the scenario to play it on: its own (with `params`
// overrides) or `scenario_target`.
struct LoadedCheckpoint {
  Experiment e;
  uint64_t seed = 0;
  std::unique_ptr<scenarios::VectorEnv> env;  // the agent's (kept alive for it)
  std::unique_ptr<agents::Agent> agent;
  scenarios::ScenarioPtr scenario;
  agents::EvalOptions options;
  bool greedy_from_run = false;  // the mode is the run's evaluation.greedy (no flag given)
};

// The checkpoint must sit in <run>/checkpoints/ beside the run's config.json; RuntimeError otherwise.
LoadedCheckpoint LoadForEvaluation(const std::string& checkpoint, const std::string& scenario_target,
                                   const std::vector<std::string>& params, int episodes, std::optional<bool> greedy);

// The trained policy of a loaded checkpoint; `what` names the command for the refusal.
const agents::Trainer& Learner(const LoadedCheckpoint& l, const std::string& what);

// A RuntimeError when the scenario's spaces are not the policy's (as evaluation refuses).
void CheckPlayable(const LoadedCheckpoint& l, const std::string& what);

// A trained policy choosing the actions of one instance (all its agents, one row each): greedy or
// sampling as l.options says, through the run's goal filter (the gate), and its Insight(): each
// agent's action distribution and bottleneck KL, each received message's KL against the habit
// and its delivery.
class PolicyActor : public ActionSource {
 public:
  PolicyActor(const LoadedCheckpoint& l, std::string name);
  void EpisodeStart() override;
  void Act(const float* obs, const float* goal, int32_t* discrete, float* continuous) override;
  const uint8_t* Delivery() const override { return delivery_.empty() ? nullptr : delivery_.data(); }
  std::string Name() const override { return name_; }
  const StepInsight* Insight() const override { return &insight_; }

 private:
  void Observe(const agents::PolicyOutput& out, const torch::Tensor& heard, const torch::Tensor& delivered);
  agents::Policy policy_;
  const scenarios::ScenarioInfo& info_;
  bool greedy_;
  std::shared_ptr<agents::GoalFilter> filter_;
  std::string name_;
  at::Generator gen_;
  std::vector<int64_t> shape_;
  std::vector<uint8_t> delivery_;
  torch::Tensor hidden_;
  torch::Tensor fixed_goal_;  // [A, D]: the value-buffer goal (agent.goal), frozen; undefined: the scenario's
  StepInsight insight_;
};

}  // namespace infobot::runner
