// bench/gemm_bench.cpp — single-thread float32 matrix products on the dense layers' shapes, four
// backends: the system BLAS (OpenBLAS, through libblas.so.3's cblas_sgemm, exactly as
// agents/kernels/dense.cpp calls it), BLIS (its native typed bli_sgemm), libxsmm (JIT kernels from
// libxsmm_smmdispatch) and Eigen (maps of the row-major buffers, noalias() products).
//   build/infobot_bench_gemm [--seconds-per-case S] [--csv FILE] [--openblas-core NAME]
// Every product is row-major C[m, n] = beta C + op(A)[m, k] op(B)[k, n] with the transposes and the
// beta of the real kernels (dense.cpp Linear and BackwardStack): forward y = x W^T (NoTrans x Trans,
// beta 1: the bias is preloaded), weight gradient dW = dY^T X (Trans x NoTrans, beta 0), input
// gradient dX = dY W (NoTrans x NoTrans, beta 0). Each backend's result is checked against a
// double-precision triple loop before it is timed. The backends are timed round-robin (the first
// one rotates each round) and each one's median over the rounds is reported, so that the machine's
// speed drift hits all of them alike. The peak is a 1024^3 sgemm (OpenBLAS and BLIS, best of a few),
// measured before and after the cases; the larger is used. A register-only FMA loop gives the
// core's arithmetic ceiling besides. One thread: each library is set to one thread in code, and the
// bench restarts itself once without the libraries' environment variables (CleanEnvironment).
// About 570 lines, past the usual 500: the environment restart and the FMA ceiling belong with the
// measurement they make honest, and splitting one benchmark across files would hide its loop.
#include <dlfcn.h>
#include <immintrin.h>
#include <strings.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
// blis.h without its BLAS and CBLAS prototypes (the library still exports them, see
// SetUpLibraries): cblas_sgemm below is the system BLAS's, declared as dense.cpp declares it.
#define BLIS_DISABLE_BLAS
#define BLIS_DISABLE_CBLAS
#include <blis.h>
#include <libxsmm.h>

// The CBLAS entry point of the system BLAS (libblas.so.3), declared as in agents/kernels/dense.cpp:
// Debian ships no cblas.h for it.
extern "C" void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha, const float* a,
                            int lda, const float* b, int ldb, float beta, float* c, int ldc);

namespace {

constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;
constexpr int kRounds = 9;           // timing rounds per case, every backend once per round
constexpr double kTolerance = 1e-3;  // max |C - C_ref| allowed, relative to max |C_ref|
enum Backend { kOpenBlas, kBlis, kXsmm, kEigen, kBackends };
const char* const kNames[kBackends] = {"OpenBLAS", "BLIS", "libxsmm", "Eigen"};

using Clock = std::chrono::steady_clock;
using RowMat = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

[[noreturn]] void Die(const std::string& msg) {
  std::fprintf(stderr, "infobot_bench_gemm: %s\n", msg.c_str());
  std::exit(1);
}

size_t Sz(int rows, int cols) {
  return static_cast<size_t>(rows) * static_cast<size_t>(cols);
}

// One product: row-major C[m, n] = beta C + op(A) op(B). A is stored [k, m] when trans_a, else
// [m, k]; B is stored [n, k] when trans_b, else [k, n]; C is [m, n]. Every buffer is contiguous, so
// the leading dimensions are the stored row lengths.
struct Gemm {
  int rows, in, out;    // the layer: x [rows, in], W [out, in], y [rows, out]
  const char* product;  // "fwd", "dW" or "dX"
  int m, n, k;
  bool trans_a, trans_b;
  float beta;
  int lda() const { return trans_a ? m : k; }
  int ldb() const { return trans_b ? k : n; }
  double flops() const { return 2.0 * m * n * k; }
};

// The three products of y [rows, out] = x [rows, in] W^T, W [out, in], as dense.cpp computes them.
std::vector<Gemm> LayerProducts(int rows, int in, int out) {
  return {
      {rows, in, out, "fwd", rows, out, in, false, true, 1.f},  // y [rows, out] += x [rows, in] . W^T
      {rows, in, out, "dW", out, in, rows, true, false, 0.f},   // dW [out, in] = dY^T [out, rows] . x [rows, in]
      {rows, in, out, "dX", rows, in, out, false, false, 0.f},  // dX [rows, in] = dY [rows, out] . W [out, in]
  };
}

struct Operands {
  std::vector<float> a;   // A as stored: [k, m] if trans_a, else [m, k]
  std::vector<float> b;   // B as stored: [n, k] if trans_b, else [k, n]
  std::vector<float> c0;  // C's value before the product [m, n] (the bias rows; read when beta = 1)
};

Operands RandomOperands(const Gemm& g, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  Operands o{std::vector<float>(Sz(g.m, g.k)), std::vector<float>(Sz(g.k, g.n)), std::vector<float>(Sz(g.m, g.n))};
  for (auto* v : {&o.a, &o.b, &o.c0})
    for (float& x : *v) x = u(rng);
  return o;
}

// One backend set up for one product: its own output and a call that computes it.
struct Runner {
  std::function<void()> call;
  std::vector<float> c;          // C [m, n]
  std::vector<float> copy_a;     // libxsmm without a transposing kernel: op(A) [m, k], made once, untimed
  std::vector<float> copy_b;     // the same for op(B) [k, n]
  bool transposed_copy = false;  // timed on copy_a / copy_b rather than with the transpose
  bool available = true;
};

void SetUpOpenBlas(const Gemm& g, const Operands& o, Runner& r) {
  r.c.assign(Sz(g.m, g.n), 0.f);
  const float *a = o.a.data(), *b = o.b.data();
  float* c = r.c.data();
  const int ta = g.trans_a ? kTrans : kNoTrans, tb = g.trans_b ? kTrans : kNoTrans;
  r.call = [=] { cblas_sgemm(kRowMajor, ta, tb, g.m, g.n, g.k, 1.f, a, g.lda(), b, g.ldb(), g.beta, c, g.n); };
}

// Row-major for BLIS: row stride = leading dimension, column stride 1.
void SetUpBlis(const Gemm& g, const Operands& o, Runner& r) {
  r.c.assign(Sz(g.m, g.n), 0.f);
  float* a = const_cast<float*>(o.a.data());  // bli_sgemm's prototype is not const-correct; it only reads
  float* b = const_cast<float*>(o.b.data());
  float* c = r.c.data();
  const trans_t ta = g.trans_a ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE,
                tb = g.trans_b ? BLIS_TRANSPOSE : BLIS_NO_TRANSPOSE;
  r.call = [=] {
    float alpha = 1.f, beta = g.beta;
    bli_sgemm(ta, tb, g.m, g.n, g.k, &alpha, a, g.lda(), 1, b, g.ldb(), 1, &beta, c, g.n, 1);
  };
}

// dst [cols, rows] = src^T, src [rows, cols] row-major.
void Transpose(const std::vector<float>& src, int rows, int cols, std::vector<float>& dst) {
  dst.resize(Sz(rows, cols));
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) dst[Sz(j, rows) + i] = src[Sz(i, cols) + j];
}

// Column-major kernel C^T [n, m] = first [n, k] . second [k, m] (ld of C^T: n).
libxsmm_smmfunction XsmmDispatch(const Gemm& g, libxsmm_blasint ld_first, libxsmm_blasint ld_second, int flags) {
  const libxsmm_blasint ldc = g.n;
  const float alpha = 1.f, beta = g.beta;
  const int prefetch = LIBXSMM_GEMM_PREFETCH_NONE;
  return libxsmm_smmdispatch(g.n, g.m, g.k, &ld_first, &ld_second, &ldc, &alpha, &beta, &flags, &prefetch);
}

// libxsmm is column-major: the row-major C [m, n] is the column-major C^T [n, m] = op(B)^T op(A)^T,
// so the kernel takes B first and A second. A row-major buffer read column-major is its transpose,
// so B as stored needs the kernel's TRANS_A exactly when the row-major product transposes B, and A
// needs TRANS_B when it transposes A. Where libxsmm has no such kernel (dispatch returns NULL;
// 1.17 JITs no TRANS_A), the transposed operand is copied once here, outside the timed loop.
void SetUpXsmm(const Gemm& g, const Operands& o, Runner& r) {
  r.c.assign(Sz(g.m, g.n), 0.f);
  const float* first = o.b.data();   // the kernel's A: B as stored
  const float* second = o.a.data();  // the kernel's B: A as stored
  libxsmm_blasint ld_first = g.ldb(), ld_second = g.lda();
  const int flags = (g.trans_b ? static_cast<int>(LIBXSMM_GEMM_FLAG_TRANS_A) : 0) |
                    (g.trans_a ? static_cast<int>(LIBXSMM_GEMM_FLAG_TRANS_B) : 0);
  libxsmm_smmfunction kernel = XsmmDispatch(g, ld_first, ld_second, flags);
  if (kernel == nullptr && flags != 0) {
    if (g.trans_b) {  // op(B) [k, n] row-major = column-major [n, k]: no transpose left
      Transpose(o.b, g.n, g.k, r.copy_b);
      first = r.copy_b.data();
      ld_first = g.n;
    }
    if (g.trans_a) {  // op(A) [m, k] row-major = column-major [k, m]
      Transpose(o.a, g.k, g.m, r.copy_a);
      second = r.copy_a.data();
      ld_second = g.k;
    }
    r.transposed_copy = true;
    kernel = XsmmDispatch(g, ld_first, ld_second, 0);
  }
  if (kernel == nullptr) {
    r.available = false;
    return;
  }
  float* c = r.c.data();
  r.call = [=] { kernel(first, second, c); };
}

void SetUpEigen(const Gemm& g, const Operands& o, Runner& r) {
  r.c.assign(Sz(g.m, g.n), 0.f);
  using ConstMap = Eigen::Map<const RowMat>;
  const ConstMap a(o.a.data(), g.trans_a ? g.k : g.m, g.trans_a ? g.m : g.k);  // A as stored
  const ConstMap b(o.b.data(), g.trans_b ? g.n : g.k, g.trans_b ? g.k : g.n);  // B as stored
  Eigen::Map<RowMat> c(r.c.data(), g.m, g.n);                                  // C [m, n]
  if (!g.trans_a && g.trans_b && g.beta == 1.f)
    r.call = [=]() mutable { c.noalias() += a * b.transpose(); };
  else if (g.trans_a && !g.trans_b && g.beta == 0.f)
    r.call = [=]() mutable { c.noalias() = a.transpose() * b; };
  else if (!g.trans_a && !g.trans_b && g.beta == 0.f)
    r.call = [=]() mutable { c.noalias() = a * b; };
  else
    Die("no Eigen call for this combination of transposes and beta");
}

// Runs every backend once from C0 and compares with beta C0 + op(A) op(B) summed in double.
void Check(const Gemm& g, const Operands& o, Runner* runners) {
  std::vector<double> ref(Sz(g.m, g.n));  // C_ref [m, n]
  double scale = 0;
  for (int i = 0; i < g.m; ++i)
    for (int j = 0; j < g.n; ++j) {
      double s = g.beta * static_cast<double>(o.c0[Sz(i, g.n) + j]);
      for (int p = 0; p < g.k; ++p) {
        const float av = g.trans_a ? o.a[Sz(p, g.m) + i] : o.a[Sz(i, g.k) + p];
        const float bv = g.trans_b ? o.b[Sz(j, g.k) + p] : o.b[Sz(p, g.n) + j];
        s += static_cast<double>(av) * bv;
      }
      ref[Sz(i, g.n) + j] = s;
      scale = std::max(scale, std::fabs(s));
    }
  for (int b = 0; b < kBackends; ++b) {
    Runner& r = runners[b];
    if (!r.available) continue;
    std::copy(o.c0.begin(), o.c0.end(), r.c.begin());
    r.call();
    double err = 0;
    for (size_t i = 0; i < ref.size(); ++i) err = std::max(err, std::fabs(r.c[i] - ref[i]));
    if (!(err <= kTolerance * scale)) {
      char s[200];
      std::snprintf(s, sizeof s,
                    "rows %d, in %d, out %d, %s (m %d, n %d, k %d): max abs error %.3g > %.0e x max|C| = %.3g", g.rows,
                    g.in, g.out, g.product, g.m, g.n, g.k, err, kTolerance, kTolerance * scale);
      Die(std::string("MISMATCH: ") + kNames[b] + " on " + s);
    }
  }
}

double SecondsPerCall(Runner& r, long reps) {
  const auto t0 = Clock::now();
  for (long i = 0; i < reps; ++i) r.call();
  return std::chrono::duration<double>(Clock::now() - t0).count() / static_cast<double>(reps);
}

// The repetitions that make one batch last about batch_seconds.
long Calibrate(Runner& r, double batch_seconds) {
  SecondsPerCall(r, 1);  // warm-up
  long reps = 1;
  double t = 0;
  while ((t = SecondsPerCall(r, reps)) * static_cast<double>(reps) < 1e-3 && reps < (1L << 30)) reps *= 2;
  return std::max(1L, static_cast<long>(batch_seconds / t));
}

// Each available backend's median seconds per call over kRounds rounds, the backends interleaved
// round-robin with the first one rotating, so that a drift in the machine's speed hits all alike.
void Time(Runner* runners, int n_runners, int rounds, double seconds, double* median) {
  std::vector<int> live;
  for (int b = 0; b < n_runners; ++b)
    if (runners[b].available) live.push_back(b);
  if (live.empty()) return;
  const double batch = seconds / (rounds * static_cast<double>(live.size()));
  std::vector<long> reps(n_runners, 0);
  for (int b : live) reps[b] = Calibrate(runners[b], batch);
  std::vector<std::vector<double>> samples(n_runners);
  for (int round = 0; round < rounds; ++round)
    for (size_t i = 0; i < live.size(); ++i) {
      const int b = live[(round + i) % live.size()];
      samples[b].push_back(SecondsPerCall(runners[b], reps[b]));
    }
  for (int b : live) {
    auto& s = samples[b];
    std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
    median[b] = s[s.size() / 2];
  }
}

// The measured single-thread peak: a 1024^3 sgemm (NoTrans x NoTrans, beta 0) with OpenBLAS and
// BLIS, interleaved; best GFLOP/s of each over a few rounds.
void MeasurePeak(std::mt19937& rng, double* gflops) {
  const Gemm g{0, 0, 0, "square", 1024, 1024, 1024, false, false, 0.f};
  const Operands o = RandomOperands(g, rng);  // A [1024, 1024], B [1024, 1024], C0 unused
  Runner r[2];
  SetUpOpenBlas(g, o, r[0]);
  SetUpBlis(g, o, r[1]);
  for (int i = 0; i < 2; ++i) r[i].call();  // warm-up
  gflops[0] = gflops[1] = 0;
  for (int round = 0; round < 4; ++round)
    for (int i = 0; i < 2; ++i) gflops[i] = std::max(gflops[i], g.flops() / SecondsPerCall(r[i], 1) / 1e9);
}

// The core's FMA ceiling in GFLOP/s: independent FMAs on registers only (ACC accumulators of WIDTH
// floats), best of 5 runs of 2^21 iterations. A macro: the body must be compiled for the target.
#define INFOBOT_FMA_CEILING(NAME, TARGET, V, ACC, WIDTH, SET, FMA, FIRST)                  \
  __attribute__((target(TARGET))) double NAME() {                                          \
    V acc[ACC];                                                                            \
    for (int i = 0; i < ACC; ++i) acc[i] = SET(static_cast<float>(i));                     \
    const V x = SET(0.999999f), y = SET(1e-7f);                                            \
    double best = 0;                                                                       \
    for (int run = 0; run < 5; ++run) {                                                    \
      const auto t0 = Clock::now();                                                        \
      for (long it = 0; it < (1L << 21); ++it)                                             \
        for (int i = 0; i < ACC; ++i) acc[i] = FMA(acc[i], x, y);                          \
      const double dt = std::chrono::duration<double>(Clock::now() - t0).count();          \
      best = std::max(best, 2.0 * WIDTH * ACC * static_cast<double>(1L << 21) / dt / 1e9); \
    }                                                                                      \
    volatile float sink = 0;                                                               \
    for (int i = 0; i < ACC; ++i) sink = sink + FIRST(acc[i]);                             \
    return best;                                                                           \
  }
INFOBOT_FMA_CEILING(FmaCeiling512, "avx512f", __m512, 16, 16, _mm512_set1_ps, _mm512_fmadd_ps, _mm512_cvtss_f32)
INFOBOT_FMA_CEILING(FmaCeiling256, "avx2,fma", __m256, 12, 8, _mm256_set1_ps, _mm256_fmadd_ps, _mm256_cvtss_f32)

std::string Realpath(const char* path) {
  char* p = realpath(path, nullptr);
  const std::string s = p ? p : path;
  std::free(p);
  return s;
}

// The shared library that defines the function at fn (the executable itself if it defines it).
std::string LibraryOf(void* fn) {
  Dl_info info;
  return dladdr(fn, &info) != 0 && info.dli_fname != nullptr ? Realpath(info.dli_fname) : "(none found)";
}

// One thread in every library, the check that cblas_sgemm and bli_sgemm come from two different
// libraries, and the header's lines on the libraries. Debian's BLIS exports the whole BLAS and CBLAS
// interface too (cblas_sgemm, sgemm_ ...): each name binds to the first library in the link order
// (bench/CMakeLists.txt puts libblas.so.3 first), and BLIS's own cblas_sgemm, calling sgemm_
// through its PLT, would then run OpenBLAS's code. Hence BLIS through its native bli_sgemm.
void SetUpLibraries(const std::string& openblas_core) {
  const std::string blas = LibraryOf(reinterpret_cast<void*>(&cblas_sgemm));
  const std::string blis = LibraryOf(reinterpret_cast<void*>(&bli_sgemm));
  const std::string self = Realpath("/proc/self/exe");
  if (blas == blis || blas == self || blis == self)
    Die("cblas_sgemm (" + blas + ") and bli_sgemm (" + blis + ") must come from two different shared libraries");
  void* h = dlopen(blas.c_str(), RTLD_NOW | RTLD_NOLOAD);  // searches libblas.so.3 and its dependencies
  if (h == nullptr) Die("dlopen(" + blas + ") failed");
  if (dlsym(h, "bli_sgemm") != nullptr) Die("libblas.so.3 is BLIS (" + blas + "), not OpenBLAS");
  auto set_threads = reinterpret_cast<void (*)(int)>(dlsym(h, "openblas_set_num_threads"));
  auto get_threads = reinterpret_cast<int (*)()>(dlsym(h, "openblas_get_num_threads"));
  auto config = reinterpret_cast<char* (*)()>(dlsym(h, "openblas_get_config"));
  auto core = reinterpret_cast<char* (*)()>(dlsym(h, "openblas_get_corename"));
  if (!set_threads || !get_threads || !config || !core)
    Die("libblas.so.3 (" + blas + ") is not OpenBLAS; install libopenblas0-pthread (scripts/setup)");
  if (!openblas_core.empty() && strcasecmp(openblas_core.c_str(), core()) != 0)
    Die("OpenBLAS runs core " + std::string(core()) + ", not the " + openblas_core + " asked for");
  set_threads(1);
  bli_thread_set_num_threads(1);
  Eigen::setNbThreads(1);
  if (get_threads() != 1 || bli_thread_get_num_threads() != 1 || Eigen::nbThreads() != 1)
    Die("could not set every library to one thread");
  libxsmm_init();
  std::printf("OpenBLAS: %s, core %s, 1 thread: %s\n", config(), core(), blas.c_str());
  std::printf("BLIS:     BLIS %s, arch %s, 1 thread: %s\n", bli_info_get_version_str(),
              bli_arch_string(bli_arch_query_id()), blis.c_str());
  std::printf("libxsmm:  libxsmm %s, JIT target %s (static library)\n", LIBXSMM_VERSION, libxsmm_get_target_arch());
  std::printf("Eigen:    Eigen %d.%d.%d, SIMD %s (the project's compile flags), 1 thread\n", EIGEN_WORLD_VERSION,
              EIGEN_MAJOR_VERSION, EIGEN_MINOR_VERSION, Eigen::SimdInstructionSetsInUse());
}

std::string CpuModel() {
  std::ifstream f("/proc/cpuinfo");
  std::string line, model = "unknown", simd;
  int cpus = 0;
  while (std::getline(f, line)) {
    if (line.rfind("processor", 0) == 0) ++cpus;
    if (line.rfind("model name", 0) == 0 && model == "unknown") model = line.substr(line.find(':') + 2);
    if (line.rfind("flags", 0) == 0 && simd.empty())
      for (const char* flag : {" avx512f", " avx2", " fma"})
        if ((line + " ").find(std::string(flag) + " ") != std::string::npos) simd += flag;
  }
  return model + " (" + std::to_string(cpus) + " logical CPUs;" + simd + ")";
}

struct Result {
  Gemm g;
  double gflops[kBackends];  // 0 where the backend has no kernel
  bool transposed_copy[kBackends];
};

Result RunCase(const Gemm& g, std::mt19937& rng, double seconds) {
  const Operands o = RandomOperands(g, rng);
  Runner runners[kBackends];
  SetUpOpenBlas(g, o, runners[kOpenBlas]);
  SetUpBlis(g, o, runners[kBlis]);
  SetUpXsmm(g, o, runners[kXsmm]);
  SetUpEigen(g, o, runners[kEigen]);
  Check(g, o, runners);
  double median[kBackends] = {0, 0, 0, 0};
  Time(runners, kBackends, kRounds, seconds, median);
  Result res{g, {}, {}};
  for (int b = 0; b < kBackends; ++b) {
    res.gflops[b] = runners[b].available ? g.flops() / median[b] / 1e9 : 0;
    res.transposed_copy[b] = runners[b].transposed_copy;
  }
  return res;
}

int Winner(const Result& r, double* lead) {
  int best = 0;
  for (int b = 1; b < kBackends; ++b)
    if (r.gflops[b] > r.gflops[best]) best = b;
  double second = 0;
  for (int b = 0; b < kBackends; ++b)
    if (b != best) second = std::max(second, r.gflops[b]);
  *lead = second > 0 ? r.gflops[best] / second - 1 : 0;
  return best;
}

void PrintTable(const std::vector<Result>& results, double peak) {
  std::printf(
      "\n rows   in  out prod    m    n    k |   GFLOP/s: OpenBLAS   BLIS libxsmm  Eigen |"
      " %% of peak: OpenBLAS   BLIS libxsmm  Eigen | winner (lead over 2nd)\n");
  bool any_copy = false;
  for (const Result& r : results) {
    const Gemm& g = r.g;
    std::printf(" %4d %4d %4d %-4s %4d %4d %4d |          ", g.rows, g.in, g.out, g.product, g.m, g.n, g.k);
    for (int b = 0; b < kBackends; ++b) {
      any_copy |= r.transposed_copy[b];
      if (r.gflops[b] > 0)
        std::printf(" %6.2f%c", r.gflops[b], r.transposed_copy[b] ? '*' : ' ');
      else
        std::printf("    n/a ");
    }
    std::printf("|           ");
    for (int b = 0; b < kBackends; ++b) std::printf(" %5.1f%% ", 100 * r.gflops[b] / peak);
    double lead = 0;
    const int w = Winner(r, &lead);
    std::printf("| %s (+%.0f%%)\n", kNames[w], 100 * lead);
  }
  if (any_copy)
    std::printf(
        "* timed on a pre-transposed copy of the transposed operand (made outside the timed loop): "
        "libxsmm 1.17 JITs no kernel for that transpose\n");
}

// Geometric mean of GFLOP/s and wins per backend, per product and over all cases.
void PrintSummary(const std::vector<Result>& results) {
  std::printf("\nsummary: geometric mean GFLOP/s (wins)\n");
  for (const char* product : {"fwd", "dW", "dX", "all"}) {
    double log_sum[kBackends] = {0, 0, 0, 0};
    int wins[kBackends] = {0, 0, 0, 0}, cases = 0;
    for (const Result& r : results) {
      if (std::strcmp(product, "all") != 0 && std::strcmp(product, r.g.product) != 0) continue;
      ++cases;
      double lead = 0;
      ++wins[Winner(r, &lead)];
      for (int b = 0; b < kBackends; ++b) log_sum[b] += std::log(std::max(r.gflops[b], 1e-9));
    }
    std::printf("  %-4s (%2d cases):", product, cases);
    for (int b = 0; b < kBackends; ++b) std::printf("  %s %.2f (%d)", kNames[b], std::exp(log_sum[b] / cases), wins[b]);
    std::printf("\n");
  }
}

void WriteCsv(const std::string& path, const std::vector<Result>& results, double peak, double fma) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) Die("cannot write " + path);
  std::fprintf(f,
               "rows,in,out,product,m,n,k,backend,gflops,fraction_of_peak,fraction_of_fma_ceiling,transposed_copy\n");
  for (const Result& r : results)
    for (int b = 0; b < kBackends; ++b)
      std::fprintf(f, "%d,%d,%d,%s,%d,%d,%d,%s,%.4f,%.5f,%.5f,%s\n", r.g.rows, r.g.in, r.g.out, r.g.product, r.g.m,
                   r.g.n, r.g.k, kNames[b], r.gflops[b], r.gflops[b] / peak, fma > 0 ? r.gflops[b] / fma : 0.0,
                   r.transposed_copy[b] ? "yes" : "no");
  if (std::fclose(f) != 0) Die("cannot write " + path);
}

struct Options {
  double seconds = 0.5;       // per case, all backends and rounds together
  std::string csv;            // --csv: one row per (case, backend)
  std::string openblas_core;  // --openblas-core: OPENBLAS_CORETYPE for the restarted process
};

Options Parse(int argc, char** argv) {
  Options opt;
  const char* usage =
      "usage: infobot_bench_gemm [--seconds-per-case S (default 0.5)] [--csv FILE] "
      "[--openblas-core NAME (OPENBLAS_CORETYPE, e.g. SkylakeX; default: OpenBLAS's own choice)]";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const char* value = i + 1 < argc ? argv[i + 1] : nullptr;
    char* end = nullptr;
    if (arg == "--help" || arg == "-h") {
      std::printf("%s\n", usage);
      std::exit(0);
    } else if (arg == "--csv" && value) {
      opt.csv = argv[++i];
    } else if (arg == "--openblas-core" && value) {
      opt.openblas_core = argv[++i];
    } else if (arg == "--seconds-per-case" && value && (opt.seconds = std::strtod(value, &end)) > 0 &&
               opt.seconds <= 600 && end != value && *end == '\0') {
      ++i;
    } else {
      std::fprintf(stderr, "%s\n", usage);
      std::exit(2);
    }
  }
  return opt;
}

// The libraries read their environment as they load, before main (OpenBLAS its core type and
// thread count, BLIS its architecture, libgomp its threads), so the bench restarts itself once
// without any OPENBLAS_*, GOTO*, BLIS_*, LIBXSMM_*, OMP_* or GOMP_* variable, setting only
// OPENBLAS_CORETYPE when --openblas-core asks. Returns the names removed (in the restarted process).
std::string CleanEnvironment(char** argv, const std::string& openblas_core) {
  if (const char* removed = std::getenv("INFOBOT_BENCH_GEMM_RESTARTED")) return removed;
  std::vector<std::string> names;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string var = *e, name = var.substr(0, var.find('='));
    for (const char* prefix : {"OPENBLAS_", "GOTO", "BLIS_", "LIBXSMM_", "OMP_", "GOMP_"})
      if (name.rfind(prefix, 0) == 0) names.push_back(name);
  }
  std::string removed;
  for (const std::string& name : names) {
    removed += (removed.empty() ? "" : " ") + name;
    unsetenv(name.c_str());
  }
  if (!openblas_core.empty()) setenv("OPENBLAS_CORETYPE", openblas_core.c_str(), 1);
  setenv("INFOBOT_BENCH_GEMM_RESTARTED", removed.empty() ? "none" : removed.c_str(), 1);
  execv("/proc/self/exe", argv);
  Die("cannot restart through /proc/self/exe");
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = Parse(argc, argv);
  const std::string removed = CleanEnvironment(argv, opt.openblas_core);
  std::printf(
      "infobot_bench_gemm: float32 row-major C = op(A) op(B), one thread, median of %d interleaved rounds, "
      "%.2f s per case\nCPU:      %s\n",
      kRounds, opt.seconds, CpuModel().c_str());
  SetUpLibraries(opt.openblas_core);
  std::printf("environment: restarted without %s%s%s\n",
              removed == "none" ? "any library variable (none set)" : removed.c_str(),
              opt.openblas_core.empty() ? "" : ", with OPENBLAS_CORETYPE=", opt.openblas_core.c_str());
  if (bli_arch_query_id() == BLIS_ARCH_GENERIC)
    std::printf("note: BLIS runs its generic (unoptimised C) kernels: BLIS %s does not know this CPU\n",
                bli_info_get_version_str());
  std::mt19937 rng(20240601);
  double peak_before[2], peak_after[2];
  MeasurePeak(rng, peak_before);
  const double fma512 = __builtin_cpu_supports("avx512f") ? FmaCeiling512() : 0;
  const double fma256 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? FmaCeiling256() : 0;
  std::vector<Result> results;
  const int rows_list[] = {16, 80, 320, 512};
  const int shapes[][2] = {{20, 128}, {128, 128}, {128, 64}, {400, 256}, {256, 256}, {64, 5}, {128, 1}};
  for (int rows : rows_list) {
    std::fprintf(stderr, "infobot_bench_gemm: rows %d\n", rows);
    for (const auto& s : shapes)
      for (const Gemm& g : LayerProducts(rows, s[0], s[1])) results.push_back(RunCase(g, rng, opt.seconds));
  }
  MeasurePeak(rng, peak_after);
  const double peak = std::max({peak_before[0], peak_before[1], peak_after[0], peak_after[1]});
  std::printf(
      "peak (1024^3 sgemm, best of 4): before the cases OpenBLAS %.2f, BLIS %.2f; after OpenBLAS %.2f, "
      "BLIS %.2f GFLOP/s; %% of peak below is of %.2f\n",
      peak_before[0], peak_before[1], peak_after[0], peak_after[1], peak);
  std::printf(
      "FMA ceiling (register-only FMA loop, 0 where the CPU lacks the instructions): AVX-512 %.2f, "
      "AVX2 %.2f GFLOP/s; the sgemm peak is %.0f%% of the larger\n",
      fma512, fma256, 100 * peak / std::max({fma512, fma256, 1e-9}));
  std::printf(
      "all %zu products x %d backends matched the double-precision reference (max abs error <= %.0e x "
      "max|C|)\n",
      results.size(), kBackends, kTolerance);
  PrintTable(results, peak);
  PrintSummary(results);
  if (!opt.csv.empty()) {
    WriteCsv(opt.csv, results, peak, std::max(fma512, fma256));
    std::printf("\nCSV: %s\n", opt.csv.c_str());
  }
  return 0;
}
