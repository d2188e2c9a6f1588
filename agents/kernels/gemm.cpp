// agents/kernels/gemm.cpp — see gemm.h.
#include "agents/kernels/gemm.h"

#include <dlfcn.h>

#include <algorithm>
#include <cstddef>
#include <cstring>
#include <mutex>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>
// blis.h for its types and bli_sgemm's prototype only: BLIS is loaded with dlopen (BlisLibrary),
// and its BLAS / CBLAS prototypes are left out (they would collide with the system BLAS's names).
#define BLIS_DISABLE_BLAS
#define BLIS_DISABLE_CBLAS
#include <blis.h>
#include <libxsmm.h>

// The CBLAS entry point of the system BLAS (libblas.so.3: OpenBLAS when libopenblas0-pthread is
// installed, as scripts/setup does); declared here because Debian ships no cblas.h with it.
extern "C" void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha, const float* a,
                            int lda, const float* b, int ldb, float beta, float* c, int ldc);

namespace infobot::agents::kernels {

namespace {

constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;

size_t Sz(int rows, int cols) { return static_cast<size_t>(rows) * static_cast<size_t>(cols); }

// ---- libxsmm -------------------------------------------------------------------------------------

std::once_flag xsmm_once;

void InitXsmm() {
  std::call_once(xsmm_once, [] {
    libxsmm_init();
    libxsmm_set_verbosity(0);
    libxsmm_set_target_arch(nullptr);  // CPUID, whatever LIBXSMM_TARGET says
  });
}

// libxsmm is column-major: the row-major C [m, n] is the column-major C^T [n, m] = op(B)^T op(A)^T,
// so the kernel takes B first and A second. A row-major buffer read column-major is its transpose:
// B needs the kernel's TRANS_A exactly when the row-major product transposes B, and A needs its
// TRANS_B when the product transposes A.
libxsmm_smmfunction XsmmKernel(int m, int n, int k, int ld_first, int ld_second, int ldc, float beta, int flags) {
  const libxsmm_blasint lda = ld_first, ldb = ld_second, ldcc = ldc;
  const float alpha = 1.f;
  const int prefetch = LIBXSMM_GEMM_PREFETCH_NONE;
  return libxsmm_smmdispatch(n, m, k, &lda, &ldb, &ldcc, &alpha, &beta, &flags, &prefetch);
}

void XsmmGemm(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float beta,
              float* c, int ldc) {
  InitXsmm();
  // Per-thread copies of an operand that no JIT kernel reads transposed (TRANS_A in libxsmm 1.17).
  thread_local std::vector<float> copy_a, copy_b;
  if (tb) {  // op(B) [k, n] row-major: B [n, k] transposed, then no transpose left on B
    copy_b.resize(Sz(k, n));
    if (ldb == k) {
      Transpose(b, n, k, copy_b.data());
    } else {  // B's rows are a column block of wider rows
      for (int j = 0; j < n; ++j)
        for (int p = 0; p < k; ++p) copy_b[Sz(p, n) + j] = b[Sz(j, ldb) + p];
    }
    b = copy_b.data();
    ldb = n;
    tb = false;
  }
  const int flags = ta ? static_cast<int>(LIBXSMM_GEMM_FLAG_TRANS_B) : 0;
  libxsmm_smmfunction kernel = XsmmKernel(m, n, k, ldb, lda, ldc, beta, flags);
  if (kernel == nullptr && ta) {  // no kernel reading A transposed either: copy it too
    copy_a.resize(Sz(m, k));
    for (int i = 0; i < m; ++i)
      for (int p = 0; p < k; ++p) copy_a[Sz(i, k) + p] = a[Sz(p, lda) + i];
    a = copy_a.data();
    lda = k;
    kernel = XsmmKernel(m, n, k, ldb, lda, ldc, beta, 0);
  }
  if (kernel == nullptr)
    throw std::runtime_error("agent.matmul \"libxsmm\": libxsmm generated no kernel for a " + std::to_string(m) + "x" +
                             std::to_string(n) + "x" + std::to_string(k) +
                             " product; choose another backend (\"openblas\")");
  kernel(b, a, c);
}

// ---- OpenBLAS (the system BLAS) ------------------------------------------------------------------

std::string OpenBlasDescription() {
  using Name = char* (*)();
  auto config = reinterpret_cast<Name>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  auto core = reinterpret_cast<Name>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (!config || !core) return "openblas: the system BLAS (libblas.so.3) is not OpenBLAS";
  return std::string("openblas: ") + config() + ", core " + core() +
         " (OpenBLAS's CPU detection, or OPENBLAS_CORETYPE when set)";
}

// ---- BLIS (loaded privately) ---------------------------------------------------------------------

struct BlisLibrary {
  decltype(&bli_sgemm) sgemm = nullptr;
  std::string description;
};

const BlisLibrary& Blis() {
  static std::once_flag once;
  static BlisLibrary lib;
  static std::string error;
  std::call_once(once, [] {
    // RTLD_LOCAL: BLIS also exports the BLAS and CBLAS names (sgemm_, cblas_sgemm); kept local, they
    // never replace the system BLAS that LibTorch calls.
    void* h = dlopen("libblis.so.4", RTLD_NOW | RTLD_LOCAL);
    if (h == nullptr) {
      error = std::string("agent.matmul \"blis\": cannot load libblis.so.4 (") + dlerror() +
              "); install the Debian package libblis4 (scripts/setup) or choose another backend";
      return;
    }
    lib.sgemm = reinterpret_cast<decltype(&bli_sgemm)>(dlsym(h, "bli_sgemm"));
    auto threads = reinterpret_cast<void (*)(dim_t)>(dlsym(h, "bli_thread_set_num_threads"));
    auto version = reinterpret_cast<char* (*)()>(dlsym(h, "bli_info_get_version_str"));
    auto arch_id = reinterpret_cast<arch_t (*)()>(dlsym(h, "bli_arch_query_id"));
    auto arch_name = reinterpret_cast<char* (*)(arch_t)>(dlsym(h, "bli_arch_string"));
    if (!lib.sgemm || !threads || !version || !arch_id || !arch_name) {
      error = "agent.matmul \"blis\": libblis.so.4 lacks bli_sgemm or its info functions (not BLIS 0.9?)";
      lib.sgemm = nullptr;
      return;
    }
    threads(1);
    const std::string arch = arch_name(arch_id());
    lib.description = std::string("blis: BLIS ") + version() + ", kernels for " + arch +
                      (arch == "generic" ? " (unoptimised C: this BLIS does not know the CPU)" : "");
  });
  if (lib.sgemm == nullptr) throw std::runtime_error(error);
  return lib;
}

void BlisGemm(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float beta,
              float* c, int ldc) {
  float alpha = 1.f;
  // bli_sgemm's prototype is not const-correct; it only reads a and b. Row-major: the row stride is
  // the leading dimension, the column stride 1.
  Blis().sgemm(ta ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE, tb ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE, m, n, k, &alpha,
               const_cast<float*>(a), lda, 1, const_cast<float*>(b), ldb, 1, &beta, c, ldc, 1);
}

// ---- Eigen ---------------------------------------------------------------------------------------

using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using ConstMap = Eigen::Map<const RowMat, 0, Eigen::OuterStride<>>;
using Map = Eigen::Map<RowMat, 0, Eigen::OuterStride<>>;

template <class A, class B>
void EigenProduct(const A& a, const B& b, float beta, Map& c) {
  if (beta == 0.f)
    c.noalias() = a * b;
  else
    c.noalias() += a * b;
}

void EigenGemm(bool ta, bool tb, int m, int n, int k, const float* a, int lda, const float* b, int ldb, float beta,
               float* c, int ldc) {
  const ConstMap A(a, ta ? k : m, ta ? m : k, Eigen::OuterStride<>(lda));  // A as stored
  const ConstMap B(b, tb ? n : k, tb ? k : n, Eigen::OuterStride<>(ldb));  // B as stored
  Map C(c, m, n, Eigen::OuterStride<>(ldc));
  if (!ta && !tb) EigenProduct(A, B, beta, C);
  if (!ta && tb) EigenProduct(A, B.transpose(), beta, C);
  if (ta && !tb) EigenProduct(A.transpose(), B, beta, C);
  if (ta && tb) EigenProduct(A.transpose(), B.transpose(), beta, C);
}

}  // namespace

const char* MatmulName(Matmul m) { return kMatmulNames[static_cast<size_t>(m)].data(); }

Matmul ParseMatmul(std::string_view name) {
  for (size_t i = 0; i < kMatmulNames.size(); ++i)
    if (kMatmulNames[i] == name) return static_cast<Matmul>(i);
  std::string allowed;
  for (auto n : kMatmulNames) allowed += (allowed.empty() ? "\"" : ", \"") + std::string(n) + "\"";
  throw std::invalid_argument("unknown matmul backend \"" + std::string(name) + "\" (allowed: " + allowed + ")");
}

void InitMatmul(Matmul m) {
  if (m == Matmul::kLibxsmm) InitXsmm();
  if (m == Matmul::kBlis) Blis();
}

std::string MatmulDescription(Matmul m) {
  InitMatmul(m);
  switch (m) {
    case Matmul::kLibxsmm:
      return std::string("libxsmm: libxsmm ") + LIBXSMM_VERSION + ", JIT kernels for " + libxsmm_get_target_arch() +
             " (CPUID)";
    case Matmul::kOpenBlas:
      return OpenBlasDescription();
    case Matmul::kBlis:
      return Blis().description;
    case Matmul::kEigen:
      return std::string("eigen: Eigen ") + std::to_string(EIGEN_WORLD_VERSION) + "." +
             std::to_string(EIGEN_MAJOR_VERSION) + "." + std::to_string(EIGEN_MINOR_VERSION) + ", " +
             Eigen::SimdInstructionSetsInUse();
  }
  return "";
}

void Gemm(Matmul backend, bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda, const float* b,
          int ldb, float beta, float* c, int ldc) {
  if (beta != 0.f && beta != 1.f) throw std::invalid_argument("kernels::Gemm: beta must be 0 or 1");
  if (m <= 0 || n <= 0) return;
  if (k <= 0) {  // an empty sum: C = beta C (not every library accepts k = 0)
    if (beta == 0.f)
      for (int i = 0; i < m; ++i) std::fill(c + Sz(i, ldc), c + Sz(i, ldc) + n, 0.f);
    return;
  }
  switch (backend) {
    case Matmul::kLibxsmm:
      return XsmmGemm(trans_a, trans_b, m, n, k, a, lda, b, ldb, beta, c, ldc);
    case Matmul::kOpenBlas:
      return cblas_sgemm(kRowMajor, trans_a ? kTrans : kNoTrans, trans_b ? kTrans : kNoTrans, m, n, k, 1.f, a, lda, b,
                         ldb, beta, c, ldc);
    case Matmul::kBlis:
      return BlisGemm(trans_a, trans_b, m, n, k, a, lda, b, ldb, beta, c, ldc);
    case Matmul::kEigen:
      return EigenGemm(trans_a, trans_b, m, n, k, a, lda, b, ldb, beta, c, ldc);
  }
}

// libxsmm's transpose (column-major: src is [cols, rows] with leading dimension cols).
void Transpose(const float* src, int rows, int cols, float* dst) {
  if (rows <= 0 || cols <= 0) return;
  InitXsmm();
  libxsmm_otrans(dst, src, sizeof(float), cols, rows, cols, rows);
}

}  // namespace infobot::agents::kernels
