// agents/fast_mlp.h — the few dense kernels of a rollout's forward pass, on raw float buffers,
// without LibTorch's per-operator dispatch, autograd bookkeeping and allocations (which were most
// of the time of a 16-row forward pass: see the README's training benchmark). Matrix products go to
// the same BLAS as LibTorch's (OpenBLAS through libblas.so.3, one thread), tanh to Eigen's
// vectorised kernel (SSE in this portable build; A2C's fused path has its own, fused_a2c.cpp). PolicyImpl::Infer (policy.h) composes them; tests/agents/fast_mlp_test.cpp
// checks it against PolicyImpl::forward. No LibTorch header here.
#pragma once

#include <cmath>

namespace infobot::agents::fast {

// One latent dimension's KL(N(mu, e^lv) || N(mq, e^lq)) (the log-variances already clamped), and
// the same against N(0, I): the bottleneck's KL (agents/bottleneck.h) on raw floats.
inline float GaussianKlTerm(float mu, float lv, float mq, float lq) {
  const float diff = mu - mq;
  return 0.5f * (std::exp(lv - lq) + diff * diff * std::exp(-lq) - 1.f - (lv - lq));
}
inline float StandardKlTerm(float mu, float lv) { return 0.5f * (std::exp(lv) + mu * mu - 1.f - lv); }

// y[n, out] = x[n, in] * w[out, in]^T + b[out] (a torch::nn::Linear; w row-major as LibTorch's).
// ldx / ldy: the row strides of x and y (>= in, >= out), so that x and y can be column blocks of
// wider buffers (a concatenation without a copy).
void Linear(const float* x, int n, int in, int ldx, const float* w, const float* b, int out, float* y, int ldy);
// x[n, cols] <- tanh(x) in place, rows `ld` apart.
void Tanh(float* x, int n, int cols, int ld);


}  // namespace infobot::agents::fast
