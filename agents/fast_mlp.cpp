// agents/fast_mlp.cpp — see fast_mlp.h.
#include "agents/fast_mlp.h"

#include <algorithm>
#include <cstdint>

// The CBLAS entry point of the system BLAS (libblas.so.3: OpenBLAS when libopenblas0-pthread is
// installed, as scripts/setup does); declared here because Debian ships no cblas.h with it.
extern "C" void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha, const float* a,
                            int lda, const float* b, int ldb, float beta, float* c, int ldc);

namespace infobot::agents::fast {

namespace {
constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;
bool g_enabled = true;
}  // namespace

void SetEnabled(bool on) { g_enabled = on; }
bool Enabled() { return g_enabled; }

void Linear(const float* x, int n, int in, int ldx, const float* w, const float* b, int out, float* y, int ldy) {
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < out; ++j) y[r * ldy + j] = b ? b[j] : 0.f;
  cblas_sgemm(kRowMajor, kNoTrans, kTrans, n, out, in, 1.f, x, ldx, w, in, 1.f, y, ldy);
}

// tanh(x) = 1 - 2 / (exp(2x) + 1) on x clamped to [-9, 9] (tanh(9) is 1 in float), exp by range
// reduction: 2x / ln 2 = k + f with k an integer and |f| <= 1/2, e^(f ln 2) by its Taylor series
// to degree 6, 2^k by building the float's exponent. Absolute error below 2e-7 (the tests compare
// with LibTorch's tanh). Written as a plain loop the compiler vectorises (this file is compiled with
// -fno-trapping-math), cloned for AVX-512, AVX2 and the baseline and picked at load time.
__attribute__((target_clones("avx512f", "avx2", "default"))) void TanhRow(float* x, int n) {
  for (int i = 0; i < n; ++i) {
    const float xc = std::min(std::max(x[i], -9.f), 9.f);
    const float t = xc * 2.8853900817779268f;                       // 2x / ln 2
    const int32_t k = static_cast<int32_t>(t + 64.5f) - 64;          // nearest integer (t > -64)
    const float f = (t - static_cast<float>(k)) * 0.6931471805599453f;  // |f| <= ln(2) / 2
    float p = 1.f / 720.f;
    p = p * f + 1.f / 120.f;
    p = p * f + 1.f / 24.f;
    p = p * f + 1.f / 6.f;
    p = p * f + 0.5f;
    p = p * f + 1.f;
    p = p * f + 1.f;
    const float two_k = __builtin_bit_cast(float, (k + 127) << 23);
    x[i] = 1.f - 2.f / (p * two_k + 1.f);
  }
}

void Tanh(float* x, int n, int cols, int ld) {
  if (ld == cols) {
    TanhRow(x, n * cols);
    return;
  }
  for (int r = 0; r < n; ++r) TanhRow(x + static_cast<size_t>(r) * ld, cols);
}

}  // namespace infobot::agents::fast
