// agents/kernels/gemm.h — the matrix products of the raw-buffer kernels, on one of four libraries
// (the run's agent.matmul). The networks' products are small (16-512 rows, 5-400 inputs, 1-256
// outputs), where a BLAS tuned for large matrices is far from the core's peak;
// bench/gemm_bench.cpp measures every backend on the presets' layer shapes
// (bench/results/gemm.csv, docs/performance.md), and the default is the one that won there:
//   libxsmm   JIT-generated kernels for each shape (libxsmm 1.17, Debian's libxsmm-dev, linked
//             statically). Its code generator targets the instruction set the CPU reports
//             (CPUID); InitMatmul overrides the LIBXSMM_TARGET environment variable, so no
//             environment setting changes its kernels. It has no kernel for one transpose
//             pattern (see Gemm), which the forward pass avoids with transposed weights.
//   openblas  the system BLAS (libblas.so.3, OpenBLAS: the library LibTorch itself calls). Its
//             kernels are picked at load time by its own CPU detection, which the environment
//             variable OPENBLAS_CORETYPE overrides: the same seed can give another trajectory
//             under another OPENBLAS_CORETYPE. MatmulDescription names the core it picked.
//   blis      BLIS (libblis.so.4, loaded at first use with its symbols kept private, so that it
//             never serves LibTorch's BLAS calls). BLIS 0.9 runs its generic C kernels on CPUs it
//             does not know, which MatmulDescription says.
//   eigen     Eigen's own products, compiled with the project's portable flags (SSE2).
// Rounding: each backend sums the products in its own order and blocking, so results differ
// between backends in the last bits, and a training run's trajectory differs after a few updates.
// One machine and one backend give one trajectory per seed (libxsmm's kernels depend on the CPU's
// instruction set, not on the environment). Thread-safe; every backend runs on one thread.
// No LibTorch here; tests/agents/kernels/gemm_test.cpp holds every backend to a plain loop.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace infobot::agents::kernels {

enum class Matmul { kLibxsmm, kOpenBlas, kBlis, kEigen };
// agent.matmul's values, in Matmul's order (agents/options.cpp validates against this list).
inline constexpr std::array<std::string_view, 4> kMatmulNames = {"libxsmm", "openblas", "blis", "eigen"};
inline constexpr Matmul kDefaultMatmul = Matmul::kLibxsmm;

const char* MatmulName(Matmul m);
// The backend named `name` (one of kMatmulNames); throws std::invalid_argument naming the allowed
// values otherwise.
Matmul ParseMatmul(std::string_view name);

// Loads and sets up the backend (one thread; libxsmm's JIT target from CPUID): done by the first
// Gemm on a backend, or earlier by a caller that wants a load failure reported up front. Throws
// std::runtime_error when the library cannot be loaded (blis: libblis.so.4 missing).
void InitMatmul(Matmul m);
// One line on the backend as this process runs it: library, version and the kernels it picked
// (libxsmm's JIT target, OpenBLAS's core, BLIS's configuration).
std::string MatmulDescription(Matmul m);

// Row-major C[m, n] = beta C + op(A) op(B), alpha 1, beta 0 or 1. A is stored [k, m] when trans_a,
// else [m, k]; B is stored [n, k] when trans_b, else [k, n]; lda, ldb, ldc are the stored row
// strides. With libxsmm, a transposed B has no JIT kernel (libxsmm 1.17 generates none for that
// pattern): B is then transposed into a per-thread scratch buffer first, which costs a pass over
// B; pass pre-transposed weights where the same B is used several times (Layer::wt).
void Gemm(Matmul backend, bool trans_a, bool trans_b, int m, int n, int k, const float* a, int lda, const float* b,
          int ldb, float beta, float* c, int ldc);

// dst [cols, rows] = src [rows, cols]^T, both contiguous row-major.
void Transpose(const float* src, int rows, int cols, float* dst);

// Whether a backend multiplies faster by W^T stored than by W transposed on the fly (libxsmm):
// Workspace::Begin then keeps each layer's weights transposed for the forward passes.
inline bool WantsTransposedWeights(Matmul m) { return m == Matmul::kLibxsmm; }

}  // namespace infobot::agents::kernels
