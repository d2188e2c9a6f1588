// agents/distributions.h — action distributions over a scenario's declared action space: a
// multi-categorical part (one categorical per discrete component; a plain discrete action is one)
// and a diagonal-Gaussian part. Sampling takes the trainer's own generator.
#pragma once

#include <vector>

#include "agents/pch.h"

namespace infobot::agents {

class ActionDistribution {
 public:
  // logits: [N, sum(nvec)]; mean, log_std: [N, box_dim] (may be empty tensors when box_dim = 0).
  ActionDistribution(std::vector<int64_t> nvec, torch::Tensor logits, torch::Tensor mean, torch::Tensor log_std);

  // Discrete actions as int64 [N, nvec.size()], continuous as float [N, box_dim].
  void Sample(at::Generator& gen, torch::Tensor* discrete, torch::Tensor* continuous) const;
  void Mode(torch::Tensor* discrete, torch::Tensor* continuous) const;
  torch::Tensor LogProb(const torch::Tensor& discrete, const torch::Tensor& continuous) const;  // [N]
  torch::Tensor Entropy() const;                                                                // [N]
  // KL(this || other), summed over components, [N] (the message-vs-habit KL of the comm gate).
  torch::Tensor KL(const ActionDistribution& other) const;
  // Per-component log-probabilities [N, sum(nvec)] (normalised logits).
  const std::vector<torch::Tensor>& log_probs() const { return log_probs_; }
  // The Gaussian part's [N, box_dim] mean and log standard deviation (undefined or empty without one).
  const torch::Tensor& mean() const { return mean_; }
  const torch::Tensor& log_std() const { return log_std_; }

 private:
  std::vector<int64_t> nvec_;
  std::vector<torch::Tensor> log_probs_;  // one [N, n_k] per component
  torch::Tensor mean_, log_std_;
};

}  // namespace infobot::agents
