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
};

// Utterances against the speakers' labels (ScenarioInfo::label_names, e.g. a Mordatch speaker's
// goal type, colour and shape), counted at every evaluation step: the utterance an agent chose in a
// state, with that state's labels. Silence is counted apart and enters no statistic.
struct UtteranceCounts {
  std::vector<std::string> label_names;
  std::vector<std::vector<std::string>> label_values;
  int vocab = 0;                            // symbols, silence excluded
  int64_t silent = 0, spoken = 0;
  std::vector<int64_t> symbol;              // [vocab]
  std::vector<std::vector<int64_t>> joint;  // [label][value * vocab + symbol], label value >= 0 only

  bool empty() const { return vocab == 0; }
  double Entropy() const;                     // H(U) over spoken utterances, nats
  double MutualInformation(size_t label) const;  // plug-in I(U; label) from the joint counts, nats
  // For each symbol used: how often, and the value of each label it co-occurs with most, with
  // P(value | symbol). Markdown.
  std::string GroundingTable() const;
};

struct EvalResult {
  int episodes = 0;
  double mean_return = 0, mean_length = 0;
  double mean_kl = 0;  // bottleneck KL per agent-step over the evaluated episodes
  std::vector<std::pair<std::string, double>> metrics;  // the scenario's episode metrics, means
  std::vector<std::pair<std::string, double>> filter_stats;  // the filter's, over the whole evaluation
  UtteranceCounts utterances;  // empty when the scenario has no utterances or no labels
};

// The policy's shape must match the scenario's (RuntimeError naming both otherwise).
EvalResult Evaluate(Policy policy, const scenarios::ScenarioPtr& scenario, const EvalOptions& options);

}  // namespace infobot::agents
