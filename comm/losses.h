// comm/losses.h — the communication losses of an A2C update, behind agents/update_extension.h:
//
//  - the differentiable channel (CommOptions::differentiable): the update's second pass reads
//    straight-through messages, so listener losses reach the speakers' utterance heads of the step
//    before (as a Gumbel-softmax straight-through channel or DIAL does);
//  - Mordatch & Abbeel's auxiliary goal prediction (CommOptions::predict_goal): a linear head reads
//    each received message block (V symbols) and predicts its speaker's labels
//    (ScenarioInfo::label_names: the speaker's private goal, what its utterances should convey);
//    the update adds `coef` times the head's cross-entropy on straight-through messages, so the
//    loss trains the head to read the symbols and, through the messages, the speakers to say
//    symbols that name their goal. The head is registered in the policy (saved with it; the acting
//    network never reads it);
//  - positive signalling (CommOptions::signal_coef, Eccles et al. 2019): minus `coef` times
//    H(mean utterance distribution over the batch) - mean H(utterance distribution), an estimate
//    of I(utterance; state);
//  - the paper's action-level cost (CommOptions::kl_cost "action"): beta times
//    KL(pi(a|s,m) || pi_0(a|s)) per row and step, pi_0 the habit (the same policy with every
//    message withheld, the same bottleneck noise), subtracted from the reward (StepCost, at acting
//    time) and added to the loss (the term "action_kl", on the update's pass). The habit side is
//    detached: the gradient moves the message-conditioned policy towards the habit, never the
//    habit towards it. The bottleneck's own KL is then not priced;
//  - the learned habit (CommOptions::habit "learned"): a network pi_0(a|s) on the observation,
//    trained by the distillation term KL(pi(.|s,m) || pi_0(.|s)) with the policy side detached
//    (reported as habit_distill), whose minimiser over the messages a state is seen with is
//    E_m[pi(a|s,m)], the paper's marginal. It replaces the withheld-messages habit in the action
//    cost, in the gate (ConnectFilter) and so in the message_kl metric. Registered in the policy
//    as the head "habit" (saved with it; the acting network never reads it).
//
// Rows are instance-major (instance * agents + agent).
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "agents/options.h"
#include "agents/trainer.h"
#include "agents/update_extension.h"

namespace infobot::comm {

class CommLosses : public agents::UpdateExtension {
 public:
  // The losses `options` asks for on `trainer`'s scenario (nullptr when it asks for none); call
  // before the first update. ConfigError by path when the scenario cannot carry them: goal
  // prediction needs labels, both it and the differentiable channel need one message block per
  // other agent and a shared utterance head. Signalling is ignored (0) when the agents do not speak.
  static std::shared_ptr<CommLosses> Make(agents::Trainer& trainer, const agents::CommOptions& options);

  bool NeedsLabels() const override { return predict_coef_ > 0; }
  void Prepare(agents::PolicyImpl& policy, const agents::Rollout& rollout, agents::PolicyOutput* out) override;
  std::vector<agents::LossTerm> Terms(const agents::PolicyOutput& out) override;
  // goal_accuracy, with goal prediction on.
  std::vector<std::pair<std::string, double>> Stats() const override;
  bool PricesActions() const override { return action_cost_; }
  void ConnectFilter(agents::GoalFilter& filter) override;
  // The learned habit's distribution for observations [M, ...] (requires habit "learned").
  agents::ActionDistribution Habit(const torch::Tensor& obs);
  torch::Tensor StepCost(agents::PolicyImpl& policy, const torch::Tensor& obs, const torch::Tensor& goal,
                         const torch::Tensor& hidden, const torch::Tensor& eps, const agents::PolicyOutput& out) override;

  // goal [T, N, G] with, for every message block that holds the one-hot symbol its speaker said on
  // the step before (delivered, same episode), p - p.detach() added: the same values, with a
  // gradient path into the speaker's utterance probabilities `utter_probs` [T, N, U] of that step.
  // `said` [T, N]: the utterance each row chose.
  torch::Tensor StraightThrough(const torch::Tensor& goal, const torch::Tensor& utter_probs,
                                const torch::Tensor& said) const;
  // The head's mean cross-entropy (summed over labels) over the blocks of `goal` [T, N, G] that hold
  // a symbol and whose speaker's label is defined; `labels` [T, N, L]: each row's labels at t.
  // `accuracy` (optional): the fraction of those predictions that are right, over all labels.
  torch::Tensor GoalPredictionLoss(const torch::Tensor& goal, const torch::Tensor& labels, double* accuracy) const;
  // H(mean over rows of the utterance distribution) - mean over rows of its entropy: [] (scalar).
  torch::Tensor UtteranceInformation(const agents::ActionDistribution& dist) const;

 private:
  explicit CommLosses(const scenarios::ScenarioInfo& info) : info_(info) {}
  // Checks that the goal channel is one block of V symbols per other agent with a shared utterance
  // head and fills block_speaker_ (ConfigError at `option` otherwise).
  void ResolveMessageBlocks(const std::string& option);
  // Builds the learned habit and registers it as the head "habit" (ConfigError at /agent/comm/habit
  // when the agents' actions or observations do not allow one shared network).
  void MakeHabit(agents::Trainer& trainer);

  const scenarios::ScenarioInfo& info_;
  int utterance_component_ = -1;  // the shared utterance head's action component (-1: none)
  double signal_coef_ = 0, predict_coef_ = 0;
  bool differentiable_ = false, action_cost_ = false;
  std::optional<agents::ActionDistribution> habit_;  // Prepare's habit over the rollout (action cost)
  torch::nn::Sequential habit_net_{nullptr};  // the learned habit: flat obs -> 64 -> 64 -> logits
  std::vector<int64_t> nvec_;                 // its action components
  torch::Tensor rollout_obs_;                 // Prepare's observations, for the distillation term
  torch::Tensor block_speaker_;  // [A * (A - 1)]: the speaker of each listener's message block
  torch::nn::Linear predictor_{nullptr};  // the goal-prediction head: V -> sum of the label sizes
  std::vector<int64_t> label_sizes_;
  torch::Tensor prediction_loss_;  // Prepare's, for Terms
  double accuracy_ = 0;
};

}  // namespace infobot::comm
