// agents/fast_mlp.cpp — see fast_mlp.h.
#include "agents/fast_mlp.h"

#include <Eigen/Core>

// The CBLAS entry point of the system BLAS (libblas.so.3: OpenBLAS when libopenblas0-pthread is
// installed, as scripts/setup does); declared here because Debian ships no cblas.h with it.
extern "C" void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha, const float* a,
                            int lda, const float* b, int ldb, float beta, float* c, int ldc);

namespace infobot::agents::fast {

namespace {
constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;
}  // namespace

void Linear(const float* x, int n, int in, int ldx, const float* w, const float* b, int out, float* y, int ldy) {
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < out; ++j) y[r * ldy + j] = b ? b[j] : 0.f;
  cblas_sgemm(kRowMajor, kNoTrans, kTrans, n, out, in, 1.f, x, ldx, w, in, 1.f, y, ldy);
}

void Tanh(float* x, int n, int cols, int ld) {
  for (int r = 0; r < n; ++r) {
    Eigen::Map<Eigen::ArrayXf> row(x + static_cast<size_t>(r) * ld, cols);
    row = row.tanh();
  }
}

}  // namespace infobot::agents::fast
