// tests/agents/kernels/gemm_test.cpp — every matmul backend (agents/kernels/gemm.h) against a plain
// double-precision loop, on random shapes including the awkward ones: one row, one column, odd
// sizes, an empty sum, every transpose pattern, leading dimensions wider than the rows, beta 0 and
// 1, seeded random shapes; empty products; the transpose; the backend names; and BLIS kept out of
// LibTorch's BLAS calls.
#include <dlfcn.h>

#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "agents/kernels/gemm.h"

using namespace infobot::agents::kernels;

namespace {

struct Case {
  int m, n, k;
  bool ta, tb;
  float beta;
  int pad;  // extra floats at the end of every stored row (leading dimension = row length + pad)
};

// Fills a buffer of rows x ld with values in [-1, 1].
std::vector<float> Random(std::mt19937& rng, int rows, int ld) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  std::vector<float> v(static_cast<size_t>(rows) * ld);
  for (float& x : v) x = u(rng);
  return v;
}

// Runs one case on one backend; returns the largest error relative to max(1, max |C_ref|), or
// a negative value when a padding float (outside C's n columns) was written.
double MaxError(Matmul mm, const Case& c, std::mt19937& rng) {
  const int a_rows = c.ta ? c.k : c.m, a_cols = c.ta ? c.m : c.k;
  const int b_rows = c.tb ? c.n : c.k, b_cols = c.tb ? c.k : c.n;
  const int lda = a_cols + c.pad, ldb = b_cols + c.pad, ldc = c.n + c.pad;
  const auto a = Random(rng, a_rows, lda), b = Random(rng, b_rows, ldb);
  auto cbuf = Random(rng, c.m, ldc);
  const auto c0 = cbuf;
  Gemm(mm, c.ta, c.tb, c.m, c.n, c.k, a.data(), lda, b.data(), ldb, c.beta, cbuf.data(), ldc);
  double err = 0, scale = 1;
  for (int i = 0; i < c.m; ++i) {
    for (int j = 0; j < c.n; ++j) {
      double s = c.beta * static_cast<double>(c0[i * ldc + j]);
      for (int p = 0; p < c.k; ++p) {
        const double av = c.ta ? a[p * lda + i] : a[i * lda + p];
        const double bv = c.tb ? b[j * ldb + p] : b[p * ldb + j];
        s += av * bv;
      }
      err = std::max(err, std::fabs(cbuf[i * ldc + j] - s));
      scale = std::max(scale, std::fabs(s));
    }
    for (int j = c.n; j < ldc; ++j)
      if (cbuf[i * ldc + j] != c0[i * ldc + j]) return -1;
  }
  return err / scale;
}

// The layers' shapes and the awkward ones (one row or column, odd sizes, an empty sum), each with
// every transpose pattern, beta 0 and 1, and contiguous or padded rows; then 60 seeded random
// shapes (1..70 each way) with random transposes, beta and padding.
std::vector<Case> Cases() {
  std::vector<Case> cases;
  const int shapes[][3] = {{1, 1, 1},   {1, 128, 20}, {16, 1, 128}, {7, 5, 3},     {33, 17, 65},
                           {16, 128, 0}, {80, 64, 128}, {128, 20, 80}, {5, 64, 512}, {320, 256, 400}};
  for (const auto& s : shapes)
    for (int t = 0; t < 4; ++t)
      for (float beta : {0.f, 1.f})
        for (int pad : {0, 3}) cases.push_back({s[0], s[1], s[2], (t & 1) != 0, (t & 2) != 0, beta, pad});
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> size(1, 70), bit(0, 1), pad(0, 5);
  for (int i = 0; i < 60; ++i)
    cases.push_back({size(rng), size(rng), size(rng), bit(rng) == 1, bit(rng) == 1, bit(rng) ? 1.f : 0.f, pad(rng)});
  return cases;
}

}  // namespace

TEST_CASE("matmul: every backend equals a double-precision loop on every transpose, beta and stride", "[kernels]") {
  for (size_t b = 0; b < kMatmulNames.size(); ++b) {
    const auto mm = static_cast<Matmul>(b);
    DYNAMIC_SECTION(MatmulName(mm)) {
      std::mt19937 rng(7);
      for (const Case& c : Cases()) {
        INFO("m " << c.m << " n " << c.n << " k " << c.k << " trans_a " << c.ta << " trans_b " << c.tb << " beta "
                  << c.beta << " pad " << c.pad);
        const double err = MaxError(mm, c, rng);
        CHECK(err >= 0);  // nothing written past C's columns
        CHECK(err < 1e-5 * std::sqrt(static_cast<double>(std::max(c.k, 1))));
      }
    }
  }
}

TEST_CASE("matmul: an empty product (m or n 0) writes nothing, on every backend", "[kernels]") {
  for (size_t b = 0; b < kMatmulNames.size(); ++b) {
    float a[4] = {1, 2, 3, 4}, w[4] = {1, 2, 3, 4}, c[4] = {-1, -1, -1, -1};
    Gemm(static_cast<Matmul>(b), false, false, 0, 2, 2, a, 2, w, 2, 0.f, c, 2);
    Gemm(static_cast<Matmul>(b), false, true, 2, 0, 2, a, 2, w, 2, 0.f, c, 2);
    for (float v : c) CHECK(v == -1.f);
  }
}

TEST_CASE("matmul: the transpose moves every element, for square, wide, tall and one-element matrices", "[kernels]") {
  for (auto [rows, cols] : {std::pair{1, 1}, {3, 40}, {16, 16}, {37, 19}}) {
    std::vector<float> src(rows * cols), dst(rows * cols, -1.f);
    for (int i = 0; i < rows * cols; ++i) src[i] = static_cast<float>(i);
    Transpose(src.data(), rows, cols, dst.data());
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) CHECK(dst[j * rows + i] == src[i * cols + j]);
  }
}

TEST_CASE("matmul: names parse both ways; an unknown name is refused with the allowed values", "[kernels]") {
  for (size_t b = 0; b < kMatmulNames.size(); ++b)
    CHECK(ParseMatmul(MatmulName(static_cast<Matmul>(b))) == static_cast<Matmul>(b));
  CHECK(std::string(MatmulName(kDefaultMatmul)) == "libxsmm");
  CHECK_THROWS_WITH(ParseMatmul("mkl"), Catch::Contains("\"mkl\"") && Catch::Contains("\"libxsmm\", \"openblas\", "
                                                                                      "\"blis\", \"eigen\""));
  CHECK_THROWS_AS(Gemm(Matmul::kEigen, false, false, 1, 1, 1, nullptr, 1, nullptr, 1, 0.5f, nullptr, 1),
                  std::invalid_argument);
}

TEST_CASE("matmul: each backend describes itself; libxsmm's target is the CPU's, BLIS stays private", "[kernels]") {
  for (size_t b = 0; b < kMatmulNames.size(); ++b) {
    const auto mm = static_cast<Matmul>(b);
    const std::string d = MatmulDescription(mm);
    INFO(d);
    CHECK(d.rfind(std::string(MatmulName(mm)) + ": ", 0) == 0);
  }
  CHECK_THAT(MatmulDescription(Matmul::kLibxsmm), Catch::Contains("(CPUID)"));
  // BLIS exports sgemm_ and cblas_sgemm too: loaded with RTLD_LOCAL, the process's sgemm_ (the one
  // LibTorch calls) is still the system BLAS's.
  InitMatmul(Matmul::kBlis);
  Dl_info info{};
  void* sgemm = dlsym(RTLD_DEFAULT, "sgemm_");
  REQUIRE(sgemm != nullptr);
  REQUIRE(dladdr(sgemm, &info) != 0);
  CHECK_THAT(std::string(info.dli_fname), !Catch::Contains("blis"));
}
