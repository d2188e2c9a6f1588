// comm/gate.h — the listener gate: a received message reaches the listener's policy only when it
// would move the listener's action distribution by more than tau in KL; otherwise the listener
// acts on its habit for that message (the block reads as zeros, as a withheld message does).
//
// For each listener row and each speaker block k of its goal channel (AgentSpec::message_blocks
// blocks of equal size, the scenario's received utterances), the gate compares
//     pi_k(a | s, m_k)  the policy with only message k
//     pi_0(a | s)       the habit policy: the same policy with every message withheld (zeros),
//                       which is how the listener acts when the gate withholds, or the learned
//                       habit network when one is set (SetHabit; agent.comm.habit "learned")
// (both with the bottleneck's mean latent) and keeps block k when KL(pi_k || pi_0) > tau. A policy
// that ignores its messages has KL 0 for every message, so nothing is delivered for tau >= 0. A block of zeros (a silent speaker, or a message
// the environment withheld) is not a message and is not counted. Statistics, per call of
// TakeStats(): comm_rate = delivered / present messages, message_kl = mean KL(pi_k || pi_0) over
// present messages (the gate's measure, also for tau = 0).
// tau = 0 keeps every message with any effect at all; a large tau is the no-communication limit.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "agents/goal_filter.h"

namespace infobot::comm {

class MessageGate : public agents::GoalFilter {
 public:
  // filter = false measures without withholding (every present message is delivered): the
  // message-vs-habit KL of a run that always communicates.
  // With a schedule (env steps, CommOptions::gate_warmup / tau_warmup times the budget): every
  // present message is delivered for the first `open_steps` (the KL still measured), then tau
  // rises linearly from 0 over the next `tau_ramp_steps`; the statistics then add gate_open (1
  // during the open warm-up) and gate_tau (the tau applied), per TakeStats() their last values.
  MessageGate(int blocks, double tau, bool filter = true, int64_t open_steps = 0, int64_t tau_ramp_steps = 0);
  torch::Tensor Apply(agents::PolicyImpl& policy, const torch::Tensor& obs, const torch::Tensor& goal,
                      const torch::Tensor& hidden, bool count = true) override;
  std::vector<std::string> StatNames() const override;
  void SetStep(int64_t env_steps) override { step_ = env_steps; }
  // The tau applied at the current step, and whether the gate is open (its warm-up).
  double CurrentTau() const;
  bool Open() const { return step_ < open_steps_; }
  std::vector<double> TakeStats() override;

  // The per-message KL(pi_k || pi_0) of the last Apply, [N, blocks] (for tests and analysis).
  const torch::Tensor& last_kl() const { return last_kl_; }
  double tau() const { return tau_; }
  // The habit to compare with instead of the policy with every message withheld: obs [M, ...] ->
  // the habit's action distribution over M rows (comm/losses.h's learned habit).
  using HabitFn = std::function<agents::ActionDistribution(const torch::Tensor& obs)>;
  void SetHabit(HabitFn habit) { habit_ = std::move(habit); }
  bool learned_habit() const { return static_cast<bool>(habit_); }
  bool filters() const { return filter_; }  // false: measures only, delivers every present message

 private:
  int blocks_;
  double tau_;
  bool filter_;
  int64_t open_steps_ = 0, tau_ramp_steps_ = 0, step_ = 0;
  HabitFn habit_;
  double delivered_ = 0, present_ = 0, kl_sum_ = 0;
  torch::Tensor last_kl_;
};

}  // namespace infobot::comm
