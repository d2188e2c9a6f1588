// tests/agents/bottleneck_test.cpp — the bottleneck's KL and sampling.
#include "agents/bottleneck.h"

#include <catch2/catch.hpp>

using namespace infobot::agents;

TEST_CASE("Gaussian KL: zero for equal distributions, matches the closed form", "[bottleneck]") {
  const auto mu = torch::tensor({{0.3f, -1.0f}});
  const auto lv = torch::tensor({{0.2f, -0.5f}});
  CHECK(GaussianKL(mu, lv, mu, lv).item<float>() == Approx(0.0).margin(1e-6));
  // 1-D: KL(N(1, 1) || N(0, 1)) = 0.5
  CHECK(GaussianKL(torch::ones({1, 1}), torch::zeros({1, 1}), torch::zeros({1, 1}), torch::zeros({1, 1})).item<float>() ==
        Approx(0.5));
  // KL(N(0, e) || N(0, 1)) = 0.5 * (e - 1 - 1)
  CHECK(GaussianKL(torch::zeros({1, 1}), torch::ones({1, 1}), torch::zeros({1, 1}), torch::zeros({1, 1})).item<float>() ==
        Approx(0.5 * (std::exp(1.0) - 2.0)));
}

TEST_CASE("bottleneck: shapes, mean in evaluation, seeded samples in training", "[bottleneck]") {
  torch::manual_seed(0);
  BottleneckOptions o;
  o.state_dim = 5;
  o.goal_dim = 2;
  o.z_dim = 3;
  Bottleneck b(o);
  const auto h = torch::randn({4, 5}), g = torch::randn({4, 2});
  const auto eval = b->forward(h, g, torch::Tensor());
  CHECK(eval.z.sizes() == torch::IntArrayRef({4, 3}));
  CHECK(eval.kl.sizes() == torch::IntArrayRef({4}));
  CHECK(eval.decoder_input.sizes() == torch::IntArrayRef({4, 8}));
  CHECK(torch::equal(eval.z, eval.mu));
  CHECK((eval.kl >= -1e-6).all().item<bool>());
  auto gen = at::make_generator<at::CPUGeneratorImpl>(7);
  const auto eps = at::normal(0.0, 1.0, {4, 3}, gen);
  const auto s1 = b->forward(h, g, eps), s2 = b->forward(h, g, eps);
  CHECK(torch::equal(s1.z, s2.z));
  CHECK_FALSE(torch::equal(s1.z, s1.mu));
}

TEST_CASE("bottleneck: KL is zero when the encoder ignores the goal and matches the learned prior", "[bottleneck]") {
  BottleneckOptions o;
  o.state_dim = 3;
  o.goal_dim = 2;
  o.z_dim = 2;
  o.prior = "learned";
  o.hidden = {};  // linear encoder and prior, so their weights can be matched by hand
  Bottleneck b(o);
  torch::NoGradGuard no_grad;
  // Encoder weights on g set to zero, and the state part equal to the prior's: p(z|s,g) = q(z|s).
  auto enc = b->encoder()->ptr<torch::nn::LinearImpl>(0);
  auto pri = b->prior_net()->ptr<torch::nn::LinearImpl>(0);
  enc->weight.slice(1, 3, 5).zero_();
  enc->weight.slice(1, 0, 3).copy_(pri->weight);
  enc->bias.copy_(pri->bias);
  const auto out = b->forward(torch::randn({6, 3}), torch::randn({6, 2}), torch::Tensor());
  CHECK(out.kl.abs().max().item<float>() < 1e-5);
}
