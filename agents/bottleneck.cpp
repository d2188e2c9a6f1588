// agents/bottleneck.cpp — see bottleneck.h.
#include "agents/bottleneck.h"

#include "core/error.h"

namespace infobot::agents {

torch::Tensor GaussianKL(const torch::Tensor& mu_p, const torch::Tensor& lv_p, const torch::Tensor& mu_q,
                         const torch::Tensor& lv_q) {
  const auto var_ratio = torch::exp(lv_p - lv_q);
  const auto diff = (mu_p - mu_q);
  return 0.5 * (var_ratio + diff * diff * torch::exp(-lv_q) - 1.0 - (lv_p - lv_q)).sum(-1);
}

BottleneckImpl::BottleneckImpl(const BottleneckOptions& options) : options_(options) {
  INFOBOT_CHECK(options_.state_dim > 0);
  INFOBOT_CHECK(options_.goal_dim >= 0);
  INFOBOT_CHECK(options_.z_dim > 0);
  INFOBOT_CHECK(options_.prior == "normal" || options_.prior == "learned");
  auto net = [&](int in) {
    torch::nn::Sequential s;
    for (int h : options_.hidden) {
      s->push_back(torch::nn::Linear(in, h));
      s->push_back(torch::nn::Tanh());
      in = h;
    }
    s->push_back(torch::nn::Linear(in, 2 * options_.z_dim));
    return s;
  };
  encoder_ = register_module("encoder", net(options_.state_dim + options_.goal_dim));
  if (options_.prior == "learned") prior_ = register_module("prior", net(options_.state_dim));
}

BottleneckOutput BottleneckImpl::forward(const torch::Tensor& h, const torch::Tensor& g, const torch::Tensor& eps) {
  BottleneckOutput out;
  const auto stats = encoder_->forward(options_.goal_dim > 0 ? torch::cat({h, g}, -1) : h);
  auto parts = stats.chunk(2, -1);
  out.mu = parts[0];
  out.logvar = parts[1].clamp(options_.min_logvar, options_.max_logvar);
  if (eps.defined()) {
    out.z = out.mu + torch::exp(0.5 * out.logvar) * eps;
  } else {
    out.z = out.mu;
  }
  if (prior_) {
    auto q = prior_->forward(h).chunk(2, -1);
    out.kl = GaussianKL(out.mu, out.logvar, q[0], q[1].clamp(options_.min_logvar, options_.max_logvar));
  } else {
    // KL(N(mu, var) || N(0, I)) = 0.5 * sum(var + mu^2 - 1 - logvar)
    out.kl = 0.5 * (torch::exp(out.logvar) + out.mu * out.mu - 1.0 - out.logvar).sum(-1);
  }
  out.decoder_input = torch::cat({h, out.z}, -1);
  return out;
}

}  // namespace infobot::agents

