// agents/fused_a2c.cpp — see fused_a2c.h.
#include "agents/fused_a2c.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "agents/fast_mlp.h"

extern "C" void cblas_sgemm(int order, int trans_a, int trans_b, int m, int n, int k, float alpha, const float* a,
                            int lda, const float* b, int ldb, float beta, float* c, int ldc);

// The element-wise loops below are written for the compiler to vectorise (this file is compiled
// with -fno-trapping-math) and cloned for AVX-512, AVX2 and the baseline, picked at load time.
#define INFOBOT_VECTOR_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))

namespace infobot::agents::fused {

namespace {

constexpr int kRowMajor = 101, kNoTrans = 111, kTrans = 112;

size_t Sz(int rows, int cols) { return static_cast<size_t>(rows) * static_cast<size_t>(cols); }

// tanh(x) = 1 - 2 / (exp(2x) + 1) on x clamped to [-9, 9] (tanh(9) is 1 in float), exp by range
// reduction: 2x / ln 2 = k + f with k an integer and |f| <= 1/2, e^(f ln 2) by its Taylor series
// to degree 6, 2^k by building the float's exponent. Absolute error below 2e-7 (the tests compare
// with LibTorch's tanh). Faster than Eigen's tanh, which the build can only vectorise for SSE
// (fast::Tanh, kept for PolicyImpl::Infer so that the LibTorch path's runs keep their figures).
// NaN stays NaN (so that the NaN guard sees it), computed on 0 to keep the integer part defined.
INFOBOT_VECTOR_CLONES void TanhInPlace(float* x, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    const float xi = x[i];
    const bool nan = !(xi == xi);
    const float xc = std::min(std::max(nan ? 0.f : xi, -9.f), 9.f);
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
    const float y = 1.f - 2.f / (p * two_k + 1.f);
    x[i] = nan ? xi : y;
  }
}

// dy *= 1 - y^2 (tanh's derivative from its output).
INFOBOT_VECTOR_CLONES void TanhBackward(float* __restrict dy, const float* __restrict y, size_t n) {
  for (size_t i = 0; i < n; ++i) dy[i] *= 1.f - y[i] * y[i];
}

// gb[j] = sum over rows of d[r, j] (d: n x m, row-major).
INFOBOT_VECTOR_CLONES void ColumnSums(const float* __restrict d, int n, int m, float* __restrict gb) {
  for (int j = 0; j < m; ++j) gb[j] = 0.f;
  for (int r = 0; r < n; ++r)
    for (int j = 0; j < m; ++j) gb[j] += d[static_cast<size_t>(r) * m + j];
}

// Forward through a stack on rows [row0, row0 + n) of x (row stride ldx), keeping each layer's
// output in acts[l] (all rows of the rollout, so the update sees one matrix per layer).
void ForwardStack(const Stack& s, const float* x, int ldx, int row0, int n, std::vector<std::vector<float>>& acts) {
  const float* cur = x + Sz(row0, ldx);
  int ld = ldx;
  for (size_t l = 0; l < s.size(); ++l) {
    const Layer& L = s[l];
    float* y = acts[l].data() + Sz(row0, L.out);
    fast::Linear(cur, n, L.in, ld, L.w, L.b, L.out, y, L.out);
    if (L.tanh) TanhInPlace(y, Sz(n, L.out));
    cur = y;
    ld = L.out;
  }
}

// Back-propagates dy (n x the last layer's out: d L / d the stack's output) through a stack whose
// forward pass kept its outputs in acts (first n rows) on input x (row stride ldx). Writes every
// layer's weight and bias gradient; dx (optional, n x the first layer's in) receives d L / d x.
// dy and tmp are scratch (dy is consumed).
void BackwardStack(const Stack& s, const float* x, int ldx, const std::vector<std::vector<float>>& acts, int n,
              std::vector<float>& dy, std::vector<float>& tmp, float* dx) {
  for (int l = static_cast<int>(s.size()) - 1; l >= 0; --l) {
    const Layer& L = s[l];
    if (L.tanh) TanhBackward(dy.data(), acts[l].data(), Sz(n, L.out));
    const float* xin = l > 0 ? acts[l - 1].data() : x;
    const int ld = l > 0 ? s[l - 1].out : ldx;
    // gw [out, in] = dy^T [out, n] * xin [n, in]
    cblas_sgemm(kRowMajor, kTrans, kNoTrans, L.out, L.in, n, 1.f, dy.data(), L.out, xin, ld, 0.f, L.gw, L.in);
    ColumnSums(dy.data(), n, L.out, L.gb);
    if (l == 0 && dx == nullptr) break;
    float* dst = l > 0 ? (tmp.resize(Sz(n, L.in)), tmp.data()) : dx;
    // dx [n, in] = dy [n, out] * W [out, in]
    cblas_sgemm(kRowMajor, kNoTrans, kNoTrans, n, L.in, L.out, 1.f, dy.data(), L.out, L.w, L.in, 0.f, dst, L.in);
    if (l > 0) dy.swap(tmp);
  }
}

void Size(const Stack& s, int rows, std::vector<std::vector<float>>& acts) {
  acts.resize(s.size());
  for (size_t l = 0; l < s.size(); ++l) acts[l].resize(Sz(rows, s[l].out));
}

// Critic rows from [h, g] rows: themselves, or (central) each row followed by the other agents'
// rows of its instance, in index order (PolicyImpl::CriticInput).
void CriticRows(const Net& net, const float* hg, int n, float* out) {
  const int W = net.D + net.G;
  if (!net.central) {
    std::memcpy(out, hg, sizeof(float) * Sz(n, W));
    return;
  }
  const int A = net.agents;
  for (int r = 0; r < n; ++r) {
    const int base = r - r % A, i = r % A;
    float* o = out + Sz(r, A * W);
    std::memcpy(o, hg + Sz(r, W), sizeof(float) * W);
    int k = 1;
    for (int j = 0; j < A; ++j)
      if (j != i) std::memcpy(o + Sz(k++, W), hg + Sz(base + j, W), sizeof(float) * W);
  }
}

}  // namespace

INFOBOT_VECTOR_CLONES double GradNorm(const float* g, size_t n) {
  double acc[8] = {0, 0, 0, 0, 0, 0, 0, 0};
  size_t i = 0;
  for (; i + 8 <= n; i += 8)
    for (int k = 0; k < 8; ++k) acc[k] += static_cast<double>(g[i + k]) * g[i + k];
  double sum = 0;
  for (; i < n; ++i) sum += static_cast<double>(g[i]) * g[i];
  for (double a : acc) sum += a;
  return std::sqrt(sum);
}

INFOBOT_VECTOR_CLONES void ClipAndRmsProp(float* __restrict params, float* __restrict grads,
                                          float* __restrict square_avg, size_t n, double norm, double max_norm,
                                          double lr, double alpha, double eps) {
  const double coef = max_norm / (norm + 1e-6);
  const float c = coef < 1.0 ? static_cast<float>(coef) : 1.f;
  const float a = static_cast<float>(alpha), b = static_cast<float>(1.0 - alpha), e = static_cast<float>(eps),
              l = static_cast<float>(lr);
  for (size_t i = 0; i < n; ++i) {
    const float g = grads[i] * c;
    grads[i] = g;
    const float s = a * square_avg[i] + b * g * g;
    square_avg[i] = s;
    params[i] -= l * g / (std::sqrt(s) + e);
  }
}
void Workspace::Begin(const Net& net, int steps, int rows) {
  T_ = steps;
  N_ = rows;
  R_ = steps * rows;
  extra_ = 0;
  K_ = static_cast<int>(net.nvec.size());
  L_ = net.logits.out;
  B_ = net.mean.out;
  const int W = net.D + net.G;
  hg_.resize(Sz(R_, W));
  if (net.Z > 0) {
    hz_.resize(Sz(R_, net.D + net.Z));
    eps_.resize(Sz(R_, net.Z));
    Size(net.encoder, R_, enc_);
    Size(net.prior, R_, prior_);
  }
  Size(net.actor, R_, actor_);
  logp_.resize(Sz(R_, L_));
  prob_.resize(Sz(R_, L_));
  disc_.resize(Sz(R_, K_));
  mean_.resize(Sz(R_, B_));
  cont_.resize(Sz(R_, B_));
  kl_.resize(R_);
  extra_hg_.clear();
}

bool Workspace::Act(const Net& net, int t, const float* obs, const float* goal, const float* eps,
                    const float* uniforms, const float* gauss, int32_t* discrete, float* continuous, float* kl) {
  const int N = N_, D = net.D, G = net.G, Z = net.Z, W = D + G, row0 = t * N;
  float* hg = hg_.data() + Sz(row0, W);
  for (int r = 0; r < N; ++r) {
    std::memcpy(hg + Sz(r, W), obs + Sz(r, D), sizeof(float) * D);
    if (G > 0) std::memcpy(hg + Sz(r, W) + D, goal + Sz(r, G), sizeof(float) * G);
  }
  const float* actor_x = hg_.data();
  int actor_ld = W;
  float* klp = kl_.data() + row0;
  if (Z > 0) {
    ForwardStack(net.encoder, hg_.data(), W, row0, N, enc_);
    const float* st = enc_.back().data() + Sz(row0, 2 * Z);
    const float* qs = nullptr;
    if (!net.prior.empty()) {
      ForwardStack(net.prior, hg_.data(), W, row0, N, prior_);  // h = the first D columns of [h, g]
      qs = prior_.back().data() + Sz(row0, 2 * Z);
    }
    std::memcpy(eps_.data() + Sz(row0, Z), eps, sizeof(float) * Sz(N, Z));
    const float lo = net.min_logvar, hi = net.max_logvar;
    for (int r = 0; r < N; ++r) {
      float* row = hz_.data() + Sz(row0 + r, D + Z);
      std::memcpy(row, obs + Sz(r, D), sizeof(float) * D);
      const float* s = st + Sz(r, 2 * Z);
      float sum = 0.f;
      for (int k = 0; k < Z; ++k) {
        const float mu = s[k], lv = std::clamp(s[Z + k], lo, hi);
        row[D + k] = mu + std::exp(0.5f * lv) * eps[r * Z + k];
        const float* q = qs ? qs + Sz(r, 2 * Z) : nullptr;
        sum += q ? fast::GaussianKlTerm(mu, lv, q[k], std::clamp(q[Z + k], lo, hi)) : fast::StandardKlTerm(mu, lv);
      }
      klp[r] = sum;
    }
    actor_x = hz_.data();
    actor_ld = D + Z;
  } else {
    std::fill(klp, klp + N, 0.f);
  }
  std::copy(klp, klp + N, kl);
  ForwardStack(net.actor, actor_x, actor_ld, row0, N, actor_);
  const float* a = actor_.back().data() + Sz(row0, net.actor.back().out);
  const int aw = net.actor.back().out;
  if (L_ > 0) {
    float* lp = logp_.data() + Sz(row0, L_);
    fast::Linear(a, N, aw, aw, net.logits.w, net.logits.b, L_, lp, L_);
    for (int r = 0; r < N; ++r) {
      float* row = lp + Sz(r, L_);
      int off = 0;
      for (int k = 0; k < K_; ++k) {
        const int n = net.nvec[k];
        float* pr = prob_.data() + Sz(row0 + r, L_) + off;
        float mx = row[off];
        for (int j = 1; j < n; ++j) mx = std::max(mx, row[off + j]);
        float total = 0.f;
        for (int j = 0; j < n; ++j) total += (pr[j] = std::exp(row[off + j] - mx));
        const float lse = mx + std::log(total);
        if (!std::isfinite(lse)) return false;
        for (int j = 0; j < n; ++j) {
          row[off + j] -= lse;
          pr[j] /= total;
        }
        // Inverse-CDF sample with one uniform draw.
        const float u = uniforms[r * K_ + k];
        float cum = 0.f;
        int pick = n - 1;
        for (int j = 0; j < n; ++j) {
          cum += pr[j];
          if (u < cum) {
            pick = j;
            break;
          }
        }
        discrete[r * K_ + k] = pick;
        disc_[Sz(row0 + r, K_) + k] = pick;
        off += n;
      }
    }
  }
  if (B_ > 0) {
    float* m = mean_.data() + Sz(row0, B_);
    fast::Linear(a, N, aw, aw, net.mean.w, net.mean.b, B_, m, B_);
    for (int r = 0; r < N; ++r)
      for (int k = 0; k < B_; ++k) {
        const float c = m[r * B_ + k] + std::exp(net.log_std[k]) * gauss[r * B_ + k];
        if (!std::isfinite(c)) return false;
        continuous[r * B_ + k] = c;
        cont_[Sz(row0 + r, B_) + k] = c;
      }
  }
  return true;
}

int Workspace::AddExtra(const Net& net, const float* obs, const float* goal, int n) {
  const int D = net.D, G = net.G, W = D + G, first = extra_;
  extra_hg_.resize(Sz(extra_ + n, W));
  for (int r = 0; r < n; ++r) {
    float* row = extra_hg_.data() + Sz(extra_ + r, W);
    std::memcpy(row, obs + Sz(r, D), sizeof(float) * D);
    if (G > 0) std::memcpy(row + D, goal + Sz(r, G), sizeof(float) * G);
  }
  extra_ += n;
  return first;
}

const float* Workspace::Values(const Net& net, const float* next_obs, const float* next_goal) {
  const int D = net.D, G = net.G, W = D + G, CI = net.critic_in(), rows = R_ + N_ + extra_;
  critic_x_.resize(Sz(rows, CI));
  CriticRows(net, hg_.data(), R_, critic_x_.data());
  dx_.resize(Sz(N_, W));  // the next observation's [h, g] rows (dx_ is free until Backward)
  for (int r = 0; r < N_; ++r) {
    std::memcpy(dx_.data() + Sz(r, W), next_obs + Sz(r, D), sizeof(float) * D);
    if (G > 0) std::memcpy(dx_.data() + Sz(r, W) + D, next_goal + Sz(r, G), sizeof(float) * G);
  }
  CriticRows(net, dx_.data(), N_, critic_x_.data() + Sz(R_, CI));
  if (extra_ > 0) CriticRows(net, extra_hg_.data(), extra_, critic_x_.data() + Sz(R_ + N_, CI));
  Size(net.critic, rows, critic_);
  ForwardStack(net.critic, critic_x_.data(), CI, 0, rows, critic_);
  return critic_.back().data();
}

// One function on purpose (about 120 lines): the backward pass retraces Act's forward pass layer by
// layer in reverse, and reads as one derivation.
Losses Workspace::Backward(const Net& net, const float* returns, const Coefficients& c) {
  const int R = R_, D = net.D, G = net.G, Z = net.Z, W = D + G;
  const float inv = 1.f / static_cast<float>(R);
  const float cv = static_cast<float>(c.value), ce = static_cast<float>(c.entropy), beta = static_cast<float>(c.beta);
  const float* V = critic_.back().data();
  Losses out;
  std::vector<float>& adv = adv_;  // R - V
  adv.resize(R);

  // Critic: d/dV of value_coef * mean((R - V)^2).
  dy_.resize(R);
  double value_sum = 0;
  for (int i = 0; i < R; ++i) {
    adv[i] = returns[i] - V[i];
    value_sum += static_cast<double>(adv[i]) * adv[i];
    dy_[i] = -2.f * cv * adv[i] * inv;
  }
  BackwardStack(net.critic, critic_x_.data(), net.critic_in(), critic_, R, dy_, dx_, nullptr);

  // Heads: the policy-gradient and entropy terms on the logits and the Gaussian mean / log-std.
  double logp_sum = 0, entropy_sum = 0;
  const int aw = net.actor.back().out;
  const float* a = actor_.back().data();
  dy_.assign(Sz(R, aw), 0.f);  // d L / d the actor's features
  if (L_ > 0) {
    dhead_.resize(Sz(R, L_));
    for (int r = 0; r < R; ++r) {
      const float* lp = logp_.data() + Sz(r, L_);
      const float* pr = prob_.data() + Sz(r, L_);
      float* d = dhead_.data() + Sz(r, L_);
      const float w = adv[r] * inv;
      int off = 0;
      for (int k = 0; k < K_; ++k) {
        const int n = net.nvec[k], pick = disc_[Sz(r, K_) + k];
        float h = 0.f;
        for (int j = 0; j < n; ++j) h -= pr[off + j] * lp[off + j];
        entropy_sum += h;
        logp_sum += static_cast<double>(adv[r]) * lp[off + pick];
        for (int j = 0; j < n; ++j) {
          const float p = pr[off + j];
          d[off + j] = -w * ((j == pick ? 1.f : 0.f) - p) + ce * inv * p * (lp[off + j] + h);
        }
        off += n;
      }
    }
    cblas_sgemm(kRowMajor, kTrans, kNoTrans, L_, aw, R, 1.f, dhead_.data(), L_, a, aw, 0.f, net.logits.gw, aw);
    ColumnSums(dhead_.data(), R, L_, net.logits.gb);
    cblas_sgemm(kRowMajor, kNoTrans, kNoTrans, R, aw, L_, 1.f, dhead_.data(), L_, net.logits.w, aw, 0.f, dy_.data(), aw);
  }
  if (B_ > 0) {
    const double half_log_2pi = 0.5 * std::log(2.0 * M_PI);
    dmean_.resize(Sz(R, B_));
    std::vector<double> g_log_std(B_, 0.0);
    for (int r = 0; r < R; ++r) {
      const float w = adv[r] * inv;
      for (int k = 0; k < B_; ++k) {
        const float ls = net.log_std[k], sigma = std::exp(ls);
        const float z = (cont_[Sz(r, B_) + k] - mean_[Sz(r, B_) + k]) / sigma;
        dmean_[Sz(r, B_) + k] = -w * z / sigma;
        g_log_std[k] += -static_cast<double>(w) * (z * z - 1.f);
        logp_sum += static_cast<double>(adv[r]) * (-0.5 * z * z - ls - half_log_2pi);
        entropy_sum += ls + 0.5 + half_log_2pi;
      }
    }
    for (int k = 0; k < B_; ++k) net.g_log_std[k] = static_cast<float>(g_log_std[k] - ce);
    cblas_sgemm(kRowMajor, kTrans, kNoTrans, B_, aw, R, 1.f, dmean_.data(), B_, a, aw, 0.f, net.mean.gw, aw);
    ColumnSums(dmean_.data(), R, B_, net.mean.gb);
    cblas_sgemm(kRowMajor, kNoTrans, kNoTrans, R, aw, B_, 1.f, dmean_.data(), B_, net.mean.w, aw, 1.f, dy_.data(), aw);
  }

  // Actor stack; with a bottleneck, on to z and through the reparameterisation into the encoder.
  double kl_sum = 0;
  for (int i = 0; i < R; ++i) kl_sum += kl_[i];
  if (Z == 0) {
    BackwardStack(net.actor, hg_.data(), W, actor_, R, dy_, dx_, nullptr);
  } else {
    std::vector<float>& dxin = dxin_;
    dxin.resize(Sz(R, D + Z));
    BackwardStack(net.actor, hz_.data(), D + Z, actor_, R, dy_, dx_, dxin.data());
    const float lo = net.min_logvar, hi = net.max_logvar, b = beta * inv;
    const float* st = enc_.back().data();
    const float* qs = net.prior.empty() ? nullptr : prior_.back().data();
    std::vector<float>&dst = dst_, &dq = dq_;
    dst.resize(Sz(R, 2 * Z));
    dq.resize(qs ? Sz(R, 2 * Z) : 0);
    for (int r = 0; r < R; ++r) {
      for (int k = 0; k < Z; ++k) {
        const float mu = st[Sz(r, 2 * Z) + k], raw = st[Sz(r, 2 * Z) + Z + k], lv = std::clamp(raw, lo, hi);
        const float e = eps_[Sz(r, Z) + k], dz = dxin[Sz(r, D + Z) + D + k];
        float dmu = dz, dlv = dz * 0.5f * std::exp(0.5f * lv) * e;
        if (qs) {
          const float mq = qs[Sz(r, 2 * Z) + k], raw_q = qs[Sz(r, 2 * Z) + Z + k], lq = std::clamp(raw_q, lo, hi);
          const float diff = mu - mq, iv = std::exp(-lq), ratio = std::exp(lv - lq);
          dmu += b * diff * iv;
          dlv += b * 0.5f * (ratio - 1.f);
          dq[Sz(r, 2 * Z) + k] = -b * diff * iv;
          const float dlq = b * 0.5f * (1.f - ratio - diff * diff * iv);
          dq[Sz(r, 2 * Z) + Z + k] = (raw_q >= lo && raw_q <= hi) ? dlq : 0.f;
        } else {
          dmu += b * mu;
          dlv += b * 0.5f * (std::exp(lv) - 1.f);
        }
        dst[Sz(r, 2 * Z) + k] = dmu;
        dst[Sz(r, 2 * Z) + Z + k] = (raw >= lo && raw <= hi) ? dlv : 0.f;
      }
    }
    BackwardStack(net.encoder, hg_.data(), W, enc_, R, dst, dx_, nullptr);
    if (qs) BackwardStack(net.prior, hg_.data(), W, prior_, R, dq, dx_, nullptr);
  }

  out.policy = -logp_sum / R;
  out.value = value_sum / R;
  out.entropy = entropy_sum / R;
  out.kl = kl_sum / R;
  out.total = out.policy + c.value * out.value - c.entropy * out.entropy + c.beta * out.kl;
  return out;
}

}  // namespace infobot::agents::fused
