// agents/goal_filter.h — the extension point through which comm/ changes what a policy hears.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "agents/pch.h"
#include "agents/policy.h"

namespace infobot::agents {

// Transforms the goal channel before the policy sees it: the communication gate (comm/gate.h)
// withholds received messages that would not change the listener's action. The filtered goal is
// what the policy acts on and what the update trains on.
class GoalFilter {
 public:
  virtual ~GoalFilter() = default;
  // goal: [N, G] -> [N, G]. `count` = false for calls that should not enter the statistics.
  virtual torch::Tensor Apply(PolicyImpl& policy, const torch::Tensor& obs, const torch::Tensor& goal,
                              const torch::Tensor& hidden, bool count = true) = 0;
  // The trainer's env steps before each use, for filters on a schedule (the gate's warm-up).
  virtual void SetStep(int64_t env_steps) { (void)env_steps; }
  // The statistics' names (fixed), and their values since the last call (then reset).
  virtual std::vector<std::string> StatNames() const = 0;
  virtual std::vector<double> TakeStats() = 0;
  // TakeStats() paired with StatNames().
  std::vector<std::pair<std::string, double>> TakeNamedStats() {
    const auto names = StatNames();
    const auto values = TakeStats();
    std::vector<std::pair<std::string, double>> out;
    for (size_t k = 0; k < names.size(); ++k) out.emplace_back(names[k], values[k]);
    return out;
  }
};

}  // namespace infobot::agents
