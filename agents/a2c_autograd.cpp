// agents/a2c_autograd.cpp — A2C's autograd backend (a2c.h): LibTorch's forward pass and autograd,
// for the configurations the kernels do not cover (the gru body, the instruction encoder, the goal
// filter, comm/'s update extension) and for agent.fast = false. The rollout acts with
// PolicyImpl::Infer and keeps its inputs; the update runs the whole rollout through
// PolicyImpl::Sequence (the recurrent state replayed from the rollout's start) and back-propagates.
#include <algorithm>
#include <vector>

#include "agents/a2c.h"

namespace infobot::agents {

class A2C::AutogradBackend : public A2C::Backend {
 public:
  explicit AutogradBackend(A2C& a2c) : a2c_(a2c) {}

  void Begin(int steps) override {
    T_ = steps;
    N_ = a2c_.io_.rows();
    for (auto* v : {&obs_, &goal_, &eps_, &disc_, &cont_, &starts_, &labels_, &truncated_value_}) v->clear();
    truncated_value_.resize(steps);
    h0_ = a2c_.hidden_.defined() ? a2c_.hidden_.clone() : torch::Tensor();
    last_done_ = torch::zeros({N_});
  }

  void Act(int t, float* kl) override {
    A2C& a = a2c_;
    torch::NoGradGuard no_grad;
    const auto e = a.Noise(N_);
    const auto goal_in = a.Filtered(a.obs_, a.goal_, a.hidden_);
    const auto out = a.policy_->Infer(a.obs_, goal_in, a.hidden_, e, /*with_value=*/false);
    torch::Tensor d, c;
    a.Sample(out, &d, &c);
    next_hidden_ = out.hidden;
    obs_.push_back(a.obs_);
    goal_.push_back(goal_in);
    eps_.push_back(e);
    if (a.extension_ && a.extension_->NeedsLabels()) labels_.push_back(a.io_.Labels());  // e.g. the speakers' goals at t
    disc_.push_back(d);
    cont_.push_back(c);
    starts_.push_back(t == 0 ? torch::zeros({N_}) : last_done_);
    a.io_.WriteActions(d, c);
    // What beta prices in the reward: the bottleneck KL, or the extension's action cost.
    const bool actions = a.extension_ && a.extension_->PricesActions();
    const auto cost = actions ? a.extension_->StepCost(*a.policy_, a.obs_, goal_in, a.hidden_, e, out) : out.kl;
    const auto k = cost.to(torch::kFloat32).contiguous();
    std::copy(k.data_ptr<float>(), k.data_ptr<float>() + N_, kl);
  }

  void Truncated(int t) override {  // valued now: the filter and the recurrent state are this step's
    A2C& a = a2c_;
    torch::NoGradGuard no_grad;
    const auto final_obs = a.io_.FinalObs();
    const auto v = a.policy_->InferValue(final_obs, a.Filtered(final_obs, a.CurrentFinalGoal(), a.hidden_, false),
                                         a.hidden_);
    truncated_value_[t] = (v * a.io_.TimeLimitEnd()).to(torch::kFloat32).contiguous();
  }

  void Advance(int, const float* done) override {
    A2C& a = a2c_;
    last_done_ = torch::from_blob(const_cast<float*>(done), {N_}).clone();
    if (next_hidden_.defined()) a.hidden_ = next_hidden_ * (1.0 - last_done_).unsqueeze(1);
    a.obs_ = a.io_.Obs();
    if (a.goal_provider_) a.goal_provider_->Add(a.obs_, a.env_steps_);
    a.goal_ = a.CurrentGoal();
  }

  const float* Bootstrap(float* rewards, float gamma) override {
    A2C& a = a2c_;
    for (int t = 0; t < T_; ++t) {
      if (!truncated_value_[t].defined()) continue;
      const float* v = truncated_value_[t].data_ptr<float>();  // zero on the rows not truncated
      for (int i = 0; i < N_; ++i)
        if (v[i] != 0.f) rewards[static_cast<size_t>(t) * N_ + i] += gamma * v[i];
    }
    torch::NoGradGuard no_grad;
    next_value_ = a.policy_->InferValue(a.obs_, a.Filtered(a.obs_, a.goal_, a.hidden_, false), a.hidden_)
                      .to(torch::kFloat32)
                      .contiguous();
    return next_value_.data_ptr<float>();
  }

  // About 55 lines: the loss as the paper writes it, then the extension's terms.
  kernels::Losses Gradients(const float* returns, UpdateStats* stats) override {
    A2C& a = a2c_;
    const auto obs_seq = torch::stack(obs_), goal_seq = torch::stack(goal_), starts_seq = torch::stack(starts_);
    const auto eps_seq = a.policy_->has_bottleneck() ? torch::stack(eps_) : torch::Tensor();
    auto out = a.policy_->Sequence(obs_seq, goal_seq, h0_, starts_seq, eps_seq);
    if (a.extension_)  // e.g. comm/'s losses, which may run the pass again on straight-through messages
      a.extension_->Prepare(*a.policy_, Rollout{obs_seq, goal_seq, starts_seq, eps_seq, h0_, torch::stack(disc_),
                                                labels_.empty() ? torch::Tensor() : torch::stack(labels_)},
                            &out);
    const auto flat_d = disc_[0].defined() ? torch::cat(disc_) : torch::Tensor();
    const auto flat_c = cont_[0].defined() ? torch::cat(cont_) : torch::Tensor();
    const auto log_prob = out.dist.LogProb(flat_d, flat_c);
    const auto ret = torch::from_blob(const_cast<float*>(returns), {static_cast<int64_t>(T_) * N_});
    const auto advantages = ret - out.value;
    const auto policy_loss = -(advantages.detach() * log_prob).mean();
    const auto value_loss = advantages.pow(2).mean();
    const auto entropy = out.dist.Entropy().mean();
    const auto kl = out.kl.mean();
    a.CheckFinite(policy_loss, "the policy loss");
    a.CheckFinite(value_loss, "the value loss");
    a.CheckFinite(kl, "the bottleneck KL");
    const CommonOptions& c = a.common_;
    const double beta = a.Beta(), kl_weight = a.extension_ && a.extension_->PricesActions() ? 0.0 : beta;
    auto loss = policy_loss + c.value_coef * value_loss - c.entropy_coef * entropy + kl_weight * kl;
    if (a.extension_) {
      for (const auto& term : a.extension_->Terms(out)) {
        a.CheckFinite(term.value, term.what.c_str());
        loss = loss + (term.times_beta ? term.coef * beta : term.coef) * term.value;
        if (!term.stat.empty()) stats->filter_stats.emplace_back(term.stat, term.value.item<double>());
      }
      for (auto& kv : a.extension_->Stats()) stats->filter_stats.push_back(std::move(kv));
    }
    a.CheckFinite(loss, "the total loss");
    a.flat_grads_.zero_();
    loss.backward();
    kernels::Losses l;
    l.policy = policy_loss.item<double>();
    l.value = value_loss.item<double>();
    l.entropy = entropy.item<double>();
    l.kl = kl.item<double>();
    l.total = loss.item<double>();
    return l;
  }

 private:
  A2C& a2c_;
  int T_ = 0, N_ = 0;
  // The rollout, one entry per step: observation [N, obs...], the goal acted on [N, G], the
  // bottleneck noise [N, Z] (undefined without a bottleneck), the actions [N, K] / [N, box],
  // episode starts [N], labels [N, L] (when the extension needs them), and the truncated rows'
  // final-observation values [N] (zero elsewhere; undefined at steps without a truncation).
  std::vector<torch::Tensor> obs_, goal_, eps_, disc_, cont_, starts_, labels_, truncated_value_;
  torch::Tensor h0_, last_done_, next_hidden_, next_value_;
};

std::unique_ptr<A2C::Backend> A2C::MakeAutogradBackend(A2C& a2c) { return std::make_unique<AutogradBackend>(a2c); }

}  // namespace infobot::agents
