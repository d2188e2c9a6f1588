// bench/gemm_bench.cpp — single-thread float32 matrix products on the presets' dense-layer
// shapes, through the kernels' own entry point (agents/kernels/gemm.h Gemm) on each of its four
// backends: libxsmm (JIT kernels), OpenBLAS (the system BLAS, libblas.so.3), BLIS (loaded privately)
// and Eigen. Its CSV is bench/results/gemm.csv; docs/performance.md's table is made from it.
//   build/infobot_bench_gemm [--seconds-per-case S] [--csv FILE] [--summary FILE] [--commit HASH]
//                            [--openblas-core NAME]
// --csv: one row per case and backend (bench/results/gemm/cases.csv); --summary: per backend and
// product, the geometric-mean GFLOP/s, the flop-weighted fraction of the peak and the wins
// (bench/results/gemm.csv, the table of docs/performance.md); --commit: the commit column.
// Every product is row-major C[m, n] = beta C + op(A)[m, k] op(B)[k, n] with the transposes and the
// beta of the real kernels (dense.cpp Linear and BackwardStack): forward y = x W^T (NoTrans x Trans,
// beta 1: the bias is preloaded; on W^T stored for libxsmm, as Linear multiplies after
// Workspace::Begin), weight gradient dW = dY^T X (Trans x NoTrans, beta 0), input gradient
// dX = dY W (NoTrans x NoTrans, beta 0). Each backend's result is checked against a
// double-precision triple loop before it is timed. The backends are timed round-robin (the first
// one rotates each round) and each one's median over the rounds is reported, so that the machine's
// speed drift hits all of them alike. The peak is a 1024^3 sgemm (OpenBLAS and libxsmm, best of a
// few), measured before and after the cases; the larger is used. A register-only FMA loop gives the
// core's arithmetic ceiling besides. One thread: each library is set to one thread in code, and the
// bench restarts itself once without the libraries' environment variables (CleanEnvironment), so
// that OpenBLAS runs the kernels its own CPU detection picks (--openblas-core sets one instead).
// About 500 lines: the environment restart and the FMA ceiling belong with the measurement they
// make honest, and splitting one benchmark across files would hide its loop.
#include <dlfcn.h>
#include <immintrin.h>
#include <strings.h>
#include <unistd.h>

#include <algorithm>
#include <array>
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

#include "agents/kernels/gemm.h"

namespace {

namespace kernels = infobot::agents::kernels;
using kernels::Matmul;
constexpr int kRounds = 9;           // timing rounds per case, every backend once per round
constexpr double kTolerance = 1e-3;  // max |C - C_ref| allowed, relative to max |C_ref|
constexpr int kBackends = static_cast<int>(kernels::kMatmulNames.size());  // in kernels::Matmul's order
const char* Name(int b) { return kernels::MatmulName(static_cast<Matmul>(b)); }

using Clock = std::chrono::steady_clock;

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

// The A2C networks of the presets (scenarios/presets/*.json: 16 environments, 5-step rollouts, the
// default network; comm_* with the learned prior and the central critic), as infobot_bench_train
// prints their layers (in x out). Rows: the rollout's forward passes see one step's rows (16 for
// the grids, 32 for two particle agents), the critic's forward pass the update's rows plus the
// bootstrap step's, and the backward products the update's rows (5 steps).
struct PresetNet {
  const char* presets;
  int step_rows;
  std::vector<std::array<int, 3>> layers;  // in, out, 1 for the critic's layers
};

const std::vector<PresetNet>& PresetNets() {
  static const std::vector<PresetNet> nets = {
      {"tmaze_compare", 16, {{11, 64, 0}, {64, 32, 0}, {25, 128, 0}, {128, 128, 0}, {128, 4, 0},
                             {11, 128, 1}, {128, 128, 1}, {128, 1, 1}}},
      {"multiroom_generalisation", 16, {{186, 64, 0}, {64, 32, 0}, {200, 128, 0}, {128, 128, 0}, {128, 7, 0},
                                        {186, 128, 1}, {128, 128, 1}, {128, 1, 1}}},
      {"findobj_generalisation", 16, {{993, 64, 0}, {64, 32, 0}, {1000, 128, 0}, {128, 128, 0}, {128, 7, 0},
                                      {993, 128, 1}, {128, 128, 1}, {128, 1, 1}}},
      {"pacman_generalisation", 16, {{52, 64, 0}, {64, 32, 0}, {66, 128, 0}, {128, 128, 0}, {128, 4, 0},
                                     {52, 128, 1}, {128, 128, 1}, {128, 1, 1}}},
      {"comm_reference", 32, {{21, 64, 0}, {64, 32, 0}, {11, 64, 0}, {27, 128, 0}, {128, 128, 0}, {128, 15, 0},
                              {42, 128, 1}, {128, 128, 1}, {128, 1, 1}}},
      {"comm_compare", 32, {{60, 64, 0}, {64, 32, 0}, {40, 64, 0}, {56, 128, 0}, {128, 128, 0}, {128, 34, 0},
                            {120, 128, 1}, {128, 128, 1}, {128, 1, 1}}},
  };
  return nets;
}

// Every product of every preset's layers, each (rows, in, out, product) once.
std::vector<Gemm> PresetProducts() {
  std::vector<Gemm> out;
  for (const PresetNet& net : PresetNets())
    for (const auto& [in, o, critic] : net.layers) {
      const int update_rows = 5 * net.step_rows, fwd_rows = critic ? update_rows + net.step_rows : net.step_rows;
      for (const Gemm& g : LayerProducts(fwd_rows, in, o))
        if (std::strcmp(g.product, "fwd") == 0) out.push_back(g);
      for (const Gemm& g : LayerProducts(update_rows, in, o))
        if (std::strcmp(g.product, "fwd") != 0) out.push_back(g);
    }
  std::vector<Gemm> unique;
  for (const Gemm& g : out) {
    bool seen = false;
    for (const Gemm& u : unique)
      seen |= u.rows == g.rows && u.in == g.in && u.out == g.out && std::strcmp(u.product, g.product) == 0;
    if (!seen) unique.push_back(g);
  }
  return unique;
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
  std::vector<float> wt;         // fwd with transposed weights: W^T [in, out], made once, untimed
  bool transposed_copy = false;  // timed on wt (as kernels::Linear multiplies after Workspace::Begin)
};

// The product through agents/kernels/gemm.h, exactly as the kernels call it: the forward product on
// W^T stored for a backend that wants transposed weights (Workspace::Begin makes that copy once per
// rollout; its cost is in the whole A2C step, bench/train_bench.cpp).
void SetUp(Matmul mm, const Gemm& g, const Operands& o, Runner& r) {
  r.c.assign(Sz(g.m, g.n), 0.f);
  const float *a = o.a.data(), *b = o.b.data();
  float* c = r.c.data();
  if (std::strcmp(g.product, "fwd") == 0 && kernels::WantsTransposedWeights(mm)) {
    r.wt.resize(Sz(g.k, g.n));
    kernels::Transpose(b, g.n, g.k, r.wt.data());  // W [out, in] -> W^T [in, out]
    r.transposed_copy = true;
    const float* wt = r.wt.data();
    r.call = [=] { kernels::Gemm(mm, false, false, g.m, g.n, g.k, a, g.lda(), wt, g.n, g.beta, c, g.n); };
    return;
  }
  r.call = [=] { kernels::Gemm(mm, g.trans_a, g.trans_b, g.m, g.n, g.k, a, g.lda(), b, g.ldb(), g.beta, c, g.n); };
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
    std::copy(o.c0.begin(), o.c0.end(), r.c.begin());
    r.call();
    double err = 0;
    for (size_t i = 0; i < ref.size(); ++i) err = std::max(err, std::fabs(r.c[i] - ref[i]));
    if (!(err <= kTolerance * scale)) {
      char s[200];
      std::snprintf(s, sizeof s,
                    "rows %d, in %d, out %d, %s (m %d, n %d, k %d): max abs error %.3g > %.0e x max|C| = %.3g", g.rows,
                    g.in, g.out, g.product, g.m, g.n, g.k, err, kTolerance, kTolerance * scale);
      Die(std::string("MISMATCH: ") + Name(b) + " on " + s);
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
    live.push_back(b);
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

// The measured single-thread peak: a 1024^3 sgemm (NoTrans x NoTrans, beta 0) with libxsmm and
// OpenBLAS, interleaved; best GFLOP/s of each over a few rounds.
void MeasurePeak(std::mt19937& rng, double* gflops) {
  const Gemm g{0, 0, 0, "square", 1024, 1024, 1024, false, false, 0.f};
  const Operands o = RandomOperands(g, rng);  // A [1024, 1024], B [1024, 1024], C0 unused
  Runner r[2];
  SetUp(Matmul::kLibxsmm, g, o, r[0]);
  SetUp(Matmul::kOpenBlas, g, o, r[1]);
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

// One thread in every library (OpenBLAS's setter found at run time, as agents/threads.cpp does;
// gemm.h sets BLIS to one thread as it loads it), and the header's line on each backend.
void SetUpLibraries(const std::string& openblas_core) {
  auto set_threads = reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "openblas_set_num_threads"));
  auto get_threads = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_num_threads"));
  auto core = reinterpret_cast<char* (*)()>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
  if (!set_threads || !get_threads || !core)
    Die("libblas.so.3 is not OpenBLAS; install libopenblas0-pthread (scripts/setup)");
  if (!openblas_core.empty() && strcasecmp(openblas_core.c_str(), core()) != 0)
    Die("OpenBLAS runs core " + std::string(core()) + ", not the " + openblas_core + " asked for");
  set_threads(1);
  if (get_threads() != 1) Die("could not set OpenBLAS to one thread");
  for (int b = 0; b < kBackends; ++b) std::printf("  %s\n", kernels::MatmulDescription(static_cast<Matmul>(b)).c_str());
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
  for (int b = 0; b < kBackends; ++b) SetUp(static_cast<Matmul>(b), g, o, runners[b]);
  Check(g, o, runners);
  double median[kBackends] = {0, 0, 0, 0};
  Time(runners, kBackends, kRounds, seconds, median);
  Result res{g, {}, {}};
  for (int b = 0; b < kBackends; ++b) {
    res.gflops[b] = g.flops() / median[b] / 1e9;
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
      "\n rows   in  out prod    m    n    k |   GFLOP/s:  libxsmm openblas   blis  eigen |"
      " %% of peak:  libxsmm openblas   blis  eigen | winner (lead over 2nd)\n");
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
    std::printf("| %s (+%.0f%%)\n", Name(w), 100 * lead);
  }
  if (any_copy)
    std::printf(
        "* timed on W^T stored (made outside the timed loop, as Workspace::Begin makes it once per rollout): "
        "libxsmm 1.17 JITs no kernel for x W^T\n");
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
    for (int b = 0; b < kBackends; ++b) std::printf("  %s %.2f (%d)", Name(b), std::exp(log_sum[b] / cases), wins[b]);
    std::printf("\n");
  }
}

void WriteCsv(const std::string& path, const std::vector<Result>& results, double peak, double fma,
              const std::string& machine) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) Die("cannot write " + path);
  std::fprintf(f,
               "rows,in,out,product,m,n,k,backend,gflops,fraction_of_peak,fraction_of_fma_ceiling,transposed_copy,"
               "machine\n");
  for (const Result& r : results)
    for (int b = 0; b < kBackends; ++b)
      std::fprintf(f, "%d,%d,%d,%s,%d,%d,%d,%s,%.4f,%.5f,%.5f,%s,\"%s\"\n", r.g.rows, r.g.in, r.g.out, r.g.product,
                   r.g.m, r.g.n, r.g.k, Name(b), r.gflops[b], r.gflops[b] / peak, fma > 0 ? r.gflops[b] / fma : 0.0,
                   r.transposed_copy[b] ? "yes" : "no", machine.c_str());
  if (std::fclose(f) != 0) Die("cannot write " + path);
}

// Per backend and product ("all" too): cases, geometric-mean GFLOP/s, the flop-weighted fraction of
// the peak (all the products' flops over all their time: the large products weigh most), the worst
// and best case's fraction, and the cases won.
void WriteSummary(const std::string& path, const std::vector<Result>& results, double peak, const std::string& commit,
                  const std::string& machine) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) Die("cannot write " + path);
  std::fprintf(f, "backend,product,cases,gflops_geomean,weighted_pct_of_peak,pct_of_peak_min,pct_of_peak_max,wins,"
                  "peak_gflops,command,commit,machine\n");
  for (int b = 0; b < kBackends; ++b)
    for (const char* product : {"fwd", "dW", "dX", "all"}) {
      int cases = 0, wins = 0;
      double log_sum = 0, flops = 0, seconds = 0, lo = 1e9, hi = 0;
      for (const Result& r : results) {
        if (std::strcmp(product, "all") != 0 && std::strcmp(product, r.g.product) != 0) continue;
        ++cases;
        double lead = 0;
        wins += Winner(r, &lead) == b;
        log_sum += std::log(r.gflops[b]);
        flops += r.g.flops();
        seconds += r.g.flops() / (r.gflops[b] * 1e9);
        lo = std::min(lo, r.gflops[b] / peak);
        hi = std::max(hi, r.gflops[b] / peak);
      }
      std::fprintf(f, "%s,%s,%d,%.1f,%.0f,%.0f,%.0f,%d,%.0f,build/infobot_bench_gemm --summary bench/results/gemm.csv,%s,\"%s\"\n",
                   Name(b), product, cases, std::exp(log_sum / cases), 100 * flops / seconds / 1e9 / peak, 100 * lo,
                   100 * hi, wins, peak, commit.c_str(), machine.c_str());
    }
  if (std::fclose(f) != 0) Die("cannot write " + path);
}

struct Options {
  double seconds = 0.5;       // per case, all backends and rounds together
  std::string csv;            // --csv: one row per (case, backend)
  std::string summary;        // --summary: one row per (backend, product)
  std::string commit;         // --commit: the summary's commit column
  std::string openblas_core;  // --openblas-core: OPENBLAS_CORETYPE for the restarted process
};

Options Parse(int argc, char** argv) {
  Options opt;
  const char* usage =
      "usage: infobot_bench_gemm [--seconds-per-case S (default 0.5)] [--csv FILE] [--summary FILE] [--commit HASH] "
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
    } else if (arg == "--summary" && value) {
      opt.summary = argv[++i];
    } else if (arg == "--commit" && value) {
      opt.commit = argv[++i];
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
  std::mt19937 rng(20240601);
  double peak_before[2], peak_after[2];
  MeasurePeak(rng, peak_before);
  const double fma512 = __builtin_cpu_supports("avx512f") ? FmaCeiling512() : 0;
  const double fma256 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") ? FmaCeiling256() : 0;
  std::vector<Result> results;
  for (const Gemm& g : PresetProducts()) results.push_back(RunCase(g, rng, opt.seconds));
  MeasurePeak(rng, peak_after);
  const double peak = std::max({peak_before[0], peak_before[1], peak_after[0], peak_after[1]});
  std::printf(
      "peak (1024^3 sgemm, best of 4): before the cases libxsmm %.2f, OpenBLAS %.2f; after libxsmm %.2f, "
      "OpenBLAS %.2f GFLOP/s; %% of peak below is of %.2f\n",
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
  const std::string machine = CpuModel() + ", 1 thread";
  if (!opt.csv.empty()) {
    WriteCsv(opt.csv, results, peak, std::max(fma512, fma256), machine);
    std::printf("\nCSV: %s\n", opt.csv.c_str());
  }
  if (!opt.summary.empty()) {
    WriteSummary(opt.summary, results, peak, opt.commit, machine);
    std::printf("summary CSV: %s\n", opt.summary.c_str());
  }
  return 0;
}
