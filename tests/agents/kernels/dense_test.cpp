// tests/agents/kernels/dense_test.cpp — the raw-buffer kernels against the LibTorch operators they
// replace: tanh (value by value over its whole range, NaN kept), exp (against std::exp), the dense
// layer on every matmul backend, the gradient
// norm, and clipping + RMSProp against clip_grad_norm_ + torch::optim::RMSprop over several steps.
#include <catch2/catch.hpp>

#include <limits>
#include <vector>

#include "agents/kernels/dense.h"
#include "agents/pch.h"

using namespace infobot::agents;

TEST_CASE("kernels: tanh matches LibTorch's within 2e-7 over the float range, NaN stays NaN", "[kernels]") {
  std::vector<float> x;
  for (double v = -12.0; v <= 12.0; v += 1.0 / 512) x.push_back(static_cast<float>(v));
  for (float v : {0.f, -0.f, 1e-30f, -1e-30f, 1e-7f, 30.f, -30.f, 1e30f, -1e30f,
                  std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()})
    x.push_back(v);
  const auto want = torch::tanh(torch::tensor(x));
  std::vector<float> got = x;
  kernels::TanhInPlace(got.data(), got.size());
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) worst = std::max(worst, std::abs(double(got[i]) - want[i].item<double>()));
  CHECK(worst < 2e-7);
  CHECK(got.back() == -1.f);
  std::vector<float> nan{std::numeric_limits<float>::quiet_NaN(), 0.5f};
  kernels::TanhInPlace(nan.data(), nan.size());
  CHECK(std::isnan(nan[0]));
  CHECK(nan[1] == Approx(std::tanh(0.5f)).margin(2e-7));
}

TEST_CASE("kernels: exp is within 3e-7 of std::exp over float's normal range, 0 below it, NaN stays NaN", "[kernels]") {
  std::vector<float> x;
  for (double v = -87.25; v <= 88.25; v += 1.0 / 256) x.push_back(static_cast<float>(v));
  for (float v : {0.f, -0.f, 1e-30f, -1e-30f, 1e-7f, -1e-7f}) x.push_back(v);
  std::vector<float> got = x;
  kernels::ExpInPlace(got.data(), got.size());
  double worst = 0;
  for (size_t i = 0; i < x.size(); ++i) {
    const double want = std::exp(static_cast<double>(x[i]));
    worst = std::max(worst, std::abs(got[i] - want) / want);
  }
  CHECK(worst < 3e-7);
  std::vector<float> edge{-87.4f, -100.f, -std::numeric_limits<float>::infinity(), 100.f,
                          std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()};
  kernels::ExpInPlace(edge.data(), edge.size());
  CHECK(edge[0] == 0.f);
  CHECK(edge[1] == 0.f);
  CHECK(edge[2] == 0.f);
  CHECK(std::isfinite(edge[3]));  // clamped at exp(88.3): finite, near float's largest
  CHECK(edge[3] == Approx(std::exp(static_cast<double>(88.3f))).epsilon(3e-7));
  CHECK(edge[4] == edge[3]);
  CHECK(std::isnan(edge[5]));
}

TEST_CASE("kernels: a dense layer equals torch::nn::Linear, on column blocks of wider rows", "[kernels]") {
  torch::manual_seed(1);
  torch::nn::Linear lin(5, 3);
  const auto x = torch::randn({4, 7});  // the layer reads columns 0..4 of 7-wide rows
  const auto want = lin->forward(x.narrow(1, 0, 5)).detach();
  std::vector<float> y(4 * 6, -1.f);  // written into columns 0..2 of 6-wide rows
  std::vector<float> wt(5 * 3);  // the same weights transposed, as Workspace::Begin keeps them for libxsmm
  kernels::Transpose(lin->weight.data_ptr<float>(), 3, 5, wt.data());
  for (size_t m = 0; m < kernels::kMatmulNames.size(); ++m)
    for (bool transposed : {false, true}) {
      const auto mm = static_cast<kernels::Matmul>(m);
      INFO(kernels::MatmulName(mm) << (transposed ? ", transposed weights" : ""));
      kernels::Layer L;
      L.w = lin->weight.data_ptr<float>();
      L.wt = transposed ? wt.data() : nullptr;
      L.b = lin->bias.data_ptr<float>();
      L.in = 5;
      L.out = 3;
      std::fill(y.begin(), y.end(), -1.f);
      kernels::Linear(mm, L, x.data_ptr<float>(), 4, 7, y.data(), 6);
      for (int r = 0; r < 4; ++r) {
        for (int j = 0; j < 3; ++j) CHECK(y[r * 6 + j] == Approx(want[r][j].item<float>()).margin(1e-6));
        for (int j = 3; j < 6; ++j) CHECK(y[r * 6 + j] == -1.f);  // the other columns untouched
      }
    }
}

TEST_CASE("kernels: clipping and RMSProp take LibTorch's steps", "[kernels]") {
  for (double max_norm : {0.5, 100.0}) {  // clipped, and a norm under the limit
    DYNAMIC_SECTION("max_norm " << max_norm) {
      torch::manual_seed(7);
      const int64_t n = 1000;
      auto ref = torch::randn({n}).requires_grad_(true);
      std::vector<float> params(ref.data_ptr<float>(), ref.data_ptr<float>() + n), square(n, 0.f);
      torch::optim::RMSprop opt({ref}, torch::optim::RMSpropOptions(7e-4).alpha(0.99).eps(1e-5));
      for (int step = 0; step < 5; ++step) {
        const auto g = torch::randn({n}) * 0.3;
        ref.mutable_grad() = g.clone();
        const double want_norm = torch::nn::utils::clip_grad_norm_({ref}, max_norm);
        opt.step();
        std::vector<float> grads(g.data_ptr<float>(), g.data_ptr<float>() + n);
        const double norm = kernels::GradNorm(grads.data(), n);
        CHECK(norm == Approx(want_norm).epsilon(1e-6));
        kernels::ClipAndRmsProp(params.data(), grads.data(), square.data(), n, norm, max_norm, 7e-4, 0.99, 1e-5);
        double err = 0;
        for (int64_t i = 0; i < n; ++i) err = std::max(err, std::abs(double(params[i]) - ref[i].item<double>()));
        INFO("step " << step);
        CHECK(err < 1e-6);
      }
    }
  }
}
