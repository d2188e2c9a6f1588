// comm/gate.cpp — see gate.h.
#include "comm/gate.h"

#include <algorithm>

#include "core/error.h"

namespace infobot::comm {

MessageGate::MessageGate(int blocks, double tau, bool filter, int64_t open_steps, int64_t tau_ramp_steps)
    : blocks_(blocks), tau_(tau), filter_(filter), open_steps_(open_steps), tau_ramp_steps_(tau_ramp_steps) {
  INFOBOT_CHECK(blocks >= 1);
  INFOBOT_CHECK(tau >= 0.0);
  INFOBOT_CHECK(open_steps >= 0 && tau_ramp_steps >= 0);
}

std::vector<std::string> MessageGate::StatNames() const {
  if (open_steps_ == 0 && tau_ramp_steps_ == 0) return {"comm_rate", "message_kl"};
  return {"comm_rate", "message_kl", "gate_open", "gate_tau"};
}

double MessageGate::CurrentTau() const {
  if (tau_ramp_steps_ == 0) return tau_;
  const double into = static_cast<double>(std::max<int64_t>(0, step_ - open_steps_));
  return tau_ * std::min(1.0, into / static_cast<double>(tau_ramp_steps_));
}

torch::Tensor MessageGate::Apply(agents::PolicyImpl& policy, const torch::Tensor& obs, const torch::Tensor& goal,
                                 const torch::Tensor& hidden, bool count) {
  torch::NoGradGuard no_grad;
  const int64_t N = goal.size(0), G = goal.size(1), K = blocks_;
  INFOBOT_CHECK(G % K == 0);
  const int64_t V = G / K;
  const auto g = goal.view({N, K, V});
  // K copies of every row, copy k keeping only block k: [K, N, K, V] -> [K * N, G].
  const auto keep = torch::eye(K, goal.options()).view({K, 1, K, 1});
  const auto single = (g.unsqueeze(0) * keep).reshape({K * N, G});
  std::vector<int64_t> rep(obs.dim(), 1);
  rep[0] = K;
  const auto obs_k = obs.repeat(rep);
  const auto hidden_k = hidden.defined() ? hidden.repeat({K, 1}) : hidden;
  const auto with_message = policy.forward(obs_k, single, hidden_k, torch::Tensor(), /*with_value=*/false);
  const auto habit = habit_ ? habit_(obs_k)  // a learned habit, else the policy hearing nothing
                            : policy.forward(obs_k, torch::zeros_like(single), hidden_k, torch::Tensor(), false).dist;
  // KL >= 0; rounding can make a negligible effect come out a hair below zero.
  last_kl_ = with_message.dist.KL(habit).view({K, N}).t().clamp_min(0.0).contiguous();  // [N, K]
  const auto present = g.abs().sum(-1) > 0;                               // [N, K]
  const auto deliver = filter_ && !Open() ? present.logical_and(last_kl_ > CurrentTau()) : present;
  if (count) {
    delivered_ += deliver.sum().item<double>();
    present_ += present.sum().item<double>();
    kl_sum_ += (last_kl_ * present).sum().item<double>();
  }
  if (!filter_) return goal;
  return (g * deliver.unsqueeze(-1).to(goal.dtype())).view({N, G});
}

std::vector<double> MessageGate::TakeStats() {
  std::vector<double> out = {present_ > 0 ? delivered_ / present_ : 0.0, present_ > 0 ? kl_sum_ / present_ : 0.0};
  if (open_steps_ > 0 || tau_ramp_steps_ > 0) out.insert(out.end(), {Open() ? 1.0 : 0.0, CurrentTau()});
  delivered_ = present_ = kl_sum_ = 0;
  return out;
}

}  // namespace infobot::comm
