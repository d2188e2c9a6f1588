// agents/distributions.cpp — see distributions.h.
#include "agents/distributions.h"

#include <cmath>

#include "core/error.h"

namespace infobot::agents {

ActionDistribution::ActionDistribution(std::vector<int64_t> nvec, torch::Tensor logits, torch::Tensor mean,
                                       torch::Tensor log_std)
    : nvec_(std::move(nvec)), mean_(std::move(mean)), log_std_(std::move(log_std)) {
  int64_t off = 0;
  for (int64_t n : nvec_) {
    log_probs_.push_back(torch::log_softmax(logits.slice(1, off, off + n), 1));
    off += n;
  }
  if (!nvec_.empty()) INFOBOT_CHECK_EQ(off, logits.size(1));
}

void ActionDistribution::Sample(at::Generator& gen, torch::Tensor* discrete, torch::Tensor* continuous) const {
  std::vector<torch::Tensor> parts;
  for (const auto& lp : log_probs_) parts.push_back(torch::multinomial(lp.exp(), 1, true, gen));
  *discrete = parts.empty() ? torch::Tensor() : torch::cat(parts, 1);
  if (mean_.defined() && mean_.numel() > 0)
    *continuous = mean_ + log_std_.exp() * at::normal(0.0, 1.0, mean_.sizes(), gen, mean_.options());
  else
    *continuous = torch::Tensor();
}

void ActionDistribution::Mode(torch::Tensor* discrete, torch::Tensor* continuous) const {
  std::vector<torch::Tensor> parts;
  for (const auto& lp : log_probs_) parts.push_back(lp.argmax(1, true));
  *discrete = parts.empty() ? torch::Tensor() : torch::cat(parts, 1);
  *continuous = (mean_.defined() && mean_.numel() > 0) ? mean_ : torch::Tensor();
}

torch::Tensor ActionDistribution::LogProb(const torch::Tensor& discrete, const torch::Tensor& continuous) const {
  torch::Tensor total;
  for (size_t k = 0; k < log_probs_.size(); ++k) {
    const auto lp = log_probs_[k].gather(1, discrete.slice(1, k, k + 1)).squeeze(1);
    total = total.defined() ? total + lp : lp;
  }
  if (mean_.defined() && mean_.numel() > 0) {
    const auto z = (continuous - mean_) * torch::exp(-log_std_);
    const auto lp = (-0.5 * z * z - log_std_ - 0.5 * std::log(2.0 * M_PI)).sum(1);
    total = total.defined() ? total + lp : lp;
  }
  return total;
}

torch::Tensor ActionDistribution::Entropy() const {
  torch::Tensor total;
  for (const auto& lp : log_probs_) {
    const auto h = -(lp.exp() * lp).sum(1);
    total = total.defined() ? total + h : h;
  }
  if (mean_.defined() && mean_.numel() > 0) {
    const auto h = (log_std_ + 0.5 * (1.0 + std::log(2.0 * M_PI))).sum(1);
    total = total.defined() ? total + h : h;
  }
  return total;
}

torch::Tensor ActionDistribution::KL(const ActionDistribution& other) const {
  torch::Tensor total;
  for (size_t k = 0; k < log_probs_.size(); ++k) {
    const auto kl = (log_probs_[k].exp() * (log_probs_[k] - other.log_probs_[k])).sum(1);
    total = total.defined() ? total + kl : kl;
  }
  if (mean_.defined() && mean_.numel() > 0) {
    const auto var_ratio = torch::exp(2.0 * (log_std_ - other.log_std_));
    const auto d = (mean_ - other.mean_) * torch::exp(-other.log_std_);
    const auto kl = 0.5 * (var_ratio + d * d - 1.0 - 2.0 * (log_std_ - other.log_std_)).sum(1);
    total = total.defined() ? total + kl : kl;
  }
  return total;
}

}  // namespace infobot::agents
