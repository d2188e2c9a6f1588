// agents/explore/vime.h — VIME (Houthooft et al. 2016, "VIME: Variational information maximizing
// exploration"), the paper's TRPO + VIME baseline, here beside our on-policy learners (A2C, PPO,
// REINFORCE) instead of TRPO.
//
// A Bayesian neural network models the dynamics p(s' | s, a; theta): one hidden ReLU layer,
// factorised Gaussian weights theta ~ N(mu, sigma^2) with sigma = log(1 + exp(rho)), one weight
// sample per batch by the reparameterisation trick, and a Gaussian likelihood of the flattened next
// observation (std likelihood_sd). Its posterior is trained on a replay pool of transitions by the
// ELBO (the likelihood's NLL plus KL(q || prior) / pool size, the prior N(0, prior_sd^2)), in its
// own Adam, every `train_every` transitions.
//
// The bonus of a transition is the information gain, the KL between the posterior after one update
// on that transition and before. As VIME's second-order update: the step is
// lambda * H^-1 * grad of the transition's NLL, H the diagonal Hessian of the KL (1/sigma^2 for mu,
// 2 sigmoid(rho)^2 / sigma^2 for rho), whose KL is 0.5 * lambda^2 * grad^T H^-1 grad. With one
// shared weight sample the per-transition gradients are outer products of the layer's input and
// its output gradient, so every row's gain comes from a few matrix products (no per-row backward
// pass). It is divided by the mean of the last `median_window` batches' median gains (VIME's
// rule; a batch is the span between two trainings, the open one represented by the current
// step's median) and times eta (beta). The ELBO's KL term is weighted by 1 / pool size (Blundell
// et al.'s weighting; VIME's code divides by a fixed 5 batches). The gain carries the 1/2 of the
// second-order KL, which VIME's code leaves out: a constant that the normalisation removes. Deviations: VIME
// normalises the network's inputs and targets by the pool's statistics; our observations are
// bounded grids and screens, so it reads them raw.
#pragma once

#include <deque>

#include "agents/explore/bonus_nets.h"

namespace infobot::agents {

struct VimeOptions {
  double eta = 0.1;
  int64_t hidden = 64;
  double prior_sd = 0.5, likelihood_sd = 0.5, step_size = 0.01, lr = 1e-4;
  int64_t pool = 50000, batch = 10, train_every = 5000, train_steps = 500, median_window = 10;
  uint64_t seed = 0;
};

class VimeBonus : public Bonus {
 public:
  VimeBonus(int64_t obs_dim, std::vector<int64_t> nvec, int box_dim, const VimeOptions& options);
  std::string name() const override { return "vime"; }
  torch::Tensor Reward(const Transition& step) override;
  void Update() override;
  std::vector<std::pair<std::string, double>> Stats() const override;
  void Save(torch::serialize::OutputArchive& archive) const override;
  void Load(torch::serialize::InputArchive& archive) override;

  // One weight sample's standard-normal noise, per parameter: w1 [H, I], b1 [H], w2 [O, H], b2 [O].
  struct Noise {
    torch::Tensor w1, b1, w2, b2;
  };
  Noise DrawNoise();
  // The network's input [N, I] (observation and action features) and target [N, O] of a step.
  torch::Tensor Inputs(const Transition& step) const;
  // [N] each row's NLL of target under the weights mu + sigma * noise (differentiable in mu, rho).
  torch::Tensor Nll(const torch::Tensor& x, const torch::Tensor& target, const Noise& noise);
  // [N] each row's information gain 0.5 * lambda^2 * g^T H^-1 g (no gradient).
  torch::Tensor Gains(const torch::Tensor& x, const torch::Tensor& target, const Noise& noise);
  // The posterior's parameters, mu_* and rho_* (tests check Gains against autograd).
  torch::nn::Module& posterior() { return *nets_; }
  double step_size() const { return options_.step_size; }

 private:
  struct Nets : torch::nn::Module {
    torch::Tensor mu_w1, rho_w1, mu_b1, rho_b1, mu_w2, rho_w2, mu_b2, rho_b2;
  };
  void Train();  // train_steps minibatch steps of the ELBO on the pool
  double Normaliser(double current_median) const;

  VimeOptions options_;
  std::vector<int64_t> nvec_;
  int box_dim_;
  at::Generator gen_;
  std::shared_ptr<Nets> nets_;
  std::unique_ptr<torch::optim::Adam> optimizer_;
  torch::Tensor pool_in_, pool_out_;  // [pool, I], [pool, O]: the replay pool (a ring)
  int64_t pool_size_ = 0, pool_next_ = 0, since_train_ = 0;
  std::deque<double> medians_;   // the last trainings' median gains
  std::vector<float> gains_;     // the gains since the last training (their median joins medians_)
  double gain_sum_ = 0, gain_ = 0, nll_ = 0;  // for Stats
  int64_t gain_rows_ = 0;
};

}  // namespace infobot::agents
