// agents/goal_provider.h — goals for tasks that have none (MuJoCo, Atari): a buffer of the most
// recent states (20,000 by default) whose highest-value state under the current critic is the goal
// (Goyal et al.'s "recall traces"); `lowest` gives the InfoBot-low-value ablation.
//
// With a provider set (Trainer::SetGoalProvider), the policy's goal channel carries a whole state,
// so build its NetworkShape with StateGoalShape().
#pragma once

#include <functional>

#include "agents/pch.h"
#include "agents/policy.h"

namespace infobot::agents {

class ValueBufferGoal {
 public:
  ValueBufferGoal(int64_t state_dim, int64_t capacity = 20000, bool lowest = false);
  // Adds a batch of states [N, ...] (flattened), overwriting the oldest once full.
  void Add(const torch::Tensor& states);
  // Re-selects the goal: the stored state of highest (or lowest) value under `value` ([M, D] -> [M]).
  void Refresh(const std::function<torch::Tensor(const torch::Tensor&)>& value);
  // The current goal [D] (zeros until the first Refresh with a non-empty buffer).
  const torch::Tensor& goal() const { return goal_; }
  int64_t size() const { return size_; }

 private:
  torch::Tensor buffer_, goal_;
  int64_t capacity_, size_ = 0, next_ = 0;
  bool lowest_;
};

// The shape of a policy whose goal channel is a state of the scenario.
NetworkShape StateGoalShape(NetworkShape shape);

}  // namespace infobot::agents
