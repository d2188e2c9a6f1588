// agents/update_extension.h — the extension point through which comm/ adds losses to an on-policy
// update (goal prediction, positive signalling, the differentiable channel: comm/losses.h)
// without agents/ knowing about messages. A2C calls it; the other trainers refuse one.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "agents/goal_filter.h"
#include "agents/pch.h"
#include "agents/policy.h"

namespace infobot::agents {

// The rollout as the update's forward pass reads it (PolicyImpl::Sequence).
struct Rollout {
  torch::Tensor obs, goal;  // [T, N, obs...], [T, N, G]: the goal the policy acted on
  torch::Tensor starts;     // [T, N]: 1 where an episode begins at t
  torch::Tensor eps;        // [T, N, Z] the bottleneck noise, or undefined
  torch::Tensor h0;         // [N, H] the recurrent state before the rollout, or undefined
  torch::Tensor discrete;   // [T, N, K] the discrete actions taken
  torch::Tensor labels;     // [T, N, L] the scenario's labels at each step (when NeedsLabels())
};

// A term the extension adds to the loss: loss + coef * value, in the order returned. The trainer
// refuses a non-finite value naming `what`, and reports value under `stat` (when not empty).
struct LossTerm {
  std::string what;  // "the goal-prediction loss"
  torch::Tensor value;
  double coef = 0;
  std::string stat;  // "goal_prediction"
  bool times_beta = false;  // the trainer multiplies coef by its beta (on its schedule)
};

class UpdateExtension {
 public:
  virtual ~UpdateExtension() = default;
  virtual bool NeedsLabels() const = 0;
  // After the update's forward pass `*out` over `rollout`: may replace *out by another pass (the
  // differentiable channel reads straight-through messages).
  virtual void Prepare(PolicyImpl& policy, const Rollout& rollout, PolicyOutput* out) = 0;
  // The terms to add to the loss, given the pass the loss is computed on.
  virtual std::vector<LossTerm> Terms(const PolicyOutput& out) = 0;
  // Statistics of this update that are not loss terms (reported after the terms').
  virtual std::vector<std::pair<std::string, double>> Stats() const { return {}; }
  // Connects a goal filter (the trainer's, or an evaluation's) to what the extension provides, e.g.
  // comm/'s learned habit for the listener gate. Called by the trainer whenever it has both.
  virtual void ConnectFilter(GoalFilter& filter) { (void)filter; }
  // True when beta prices the extension's per-step action cost instead of the bottleneck KL
  // (comm/'s kl_cost "action"): the trainer subtracts beta * StepCost from each step's reward,
  // weighs the terms marked times_beta by beta, and leaves the bottleneck's KL unpriced.
  virtual bool PricesActions() const { return false; }
  // With PricesActions(): the cost [N] of acting from `out`, the policy's output at obs, goal,
  // hidden with bottleneck noise eps (no gradient).
  virtual torch::Tensor StepCost(PolicyImpl& policy, const torch::Tensor& obs, const torch::Tensor& goal,
                                 const torch::Tensor& hidden, const torch::Tensor& eps, const PolicyOutput& out) {
    (void)policy, (void)obs, (void)goal, (void)hidden, (void)eps;
    return out.kl;
  }
};

}  // namespace infobot::agents
