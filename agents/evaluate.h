// agents/evaluate.h — evaluation of a policy on fresh episodes of a scenario: the training scenario,
// a held-out split or a bigger world. Deterministic: the environments are seeded from `seed`
// (instances 1,000,000 + i, never a training instance) and the greedy policy takes the mode action
// with the bottleneck's mean; the stochastic one samples from its own generator seeded from `seed`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "agents/policy.h"
#include "agents/goal_filter.h"
#include "scenarios/scenario.h"
#include "scenarios/vector_env.h"

namespace infobot::agents {

struct EvalOptions {
  int episodes = 100;
  int num_envs = 16;   // instances stepped together (at most `episodes`)
  bool greedy = true;
  uint64_t seed = 0;
  bool withhold_messages = false;       // the delivery mask all zeros (communication "off")
  std::shared_ptr<GoalFilter> filter;   // e.g. the listener gate (a fresh one per evaluation)
  // Called before every counted step of instance i (its `episode`-th episode, from 0) with the
  // instance's environment and the bottleneck KL of each of its agents in that state; for
  // decision-state maps (`infobot heatmap`).
  std::function<void(int instance, int episode, const scenarios::Env& env, const float* kl)> observe;
  // Called at every step, before the environments step, with the discrete actions chosen for all
  // rows ([rows x components], instance-major) while `env`'s labels still describe the states they
  // were chosen in; for the grounding statistics (comm/grounding.h).
  std::function<void(const scenarios::VectorEnv& env, const int64_t* discrete, int64_t components)> on_actions;
};

struct EvalResult {
  int episodes = 0;
  double mean_return = 0, mean_length = 0;
  double mean_kl = 0;  // bottleneck KL per agent-step over the evaluated episodes
  std::vector<std::pair<std::string, double>> metrics;  // the scenario's episode metrics, means
  std::vector<std::pair<std::string, double>> filter_stats;  // the filter's, over the whole evaluation
};

// The policy's shape must match the scenario's (RuntimeError naming both otherwise).
EvalResult Evaluate(Policy policy, const scenarios::ScenarioPtr& scenario, const EvalOptions& options);

}  // namespace infobot::agents
