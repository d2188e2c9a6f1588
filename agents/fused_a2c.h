// agents/fused_a2c.h — A2C's rollout and update for the mlp body on raw float buffers: the
// forward pass of every rollout step keeps its activations, and the update back-propagates the A2C
// loss through them by hand (no second forward pass, no autograd graph, no per-operator dispatch).
// For the paper's small networks LibTorch's per-operator overhead, not arithmetic, was most of a
// training step (README, "Training benchmark"); this path removes it. a2c.cpp's FusedUpdate() is
// the loop that drives it, and A2C falls back to the LibTorch path (Update's generic half) for
// every configuration this file does not cover (see A2C::Fusable). tests/agents/fused_a2c_test.cpp
// checks the gradient against LibTorch's autograd on the same loss, configuration by configuration.
//
// The loss is the one of a2c.cpp, with M = T * N rows and A = R - V (returns given):
//   L = -mean(A.detach * log pi(a)) + value_coef * mean(A^2) - entropy_coef * mean(H) + beta * mean(KL)
// over multi-categorical and diagonal-Gaussian heads, the KL bottleneck (N(0, I) or learned prior)
// or none, and the local or central critic. Matrix products go to the system BLAS (one thread),
// as in fast_mlp.h. No LibTorch header here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace infobot::agents::fused {

// The L2 norm of a gradient buffer (double accumulation), as clip_grad_norm_ computes it.
double GradNorm(const float* g, size_t n);
// Gradient clipping to max_norm (given the norm above: g *= max_norm / (norm + 1e-6) when that is
// below 1), then one RMSProp step, LibTorch's (no momentum, not centred): s = alpha s + (1 - alpha)
// g^2; p -= lr g / (sqrt(s) + eps). One pass over the flat buffers.
void ClipAndRmsProp(float* params, float* grads, float* square_avg, size_t n, double norm, double max_norm, double lr,
                    double alpha, double eps);

// y = x W^T + b, then tanh when `tanh`. Pointers into the trainer's flat parameter and gradient
// buffers; w is row-major [out, in] (LibTorch's layout).
struct Layer {
  const float* w = nullptr;
  const float* b = nullptr;
  float* gw = nullptr;
  float* gb = nullptr;
  int in = 0, out = 0;
  bool tanh = false;
};
using Stack = std::vector<Layer>;

// The network, as PolicyImpl::FusedLayout describes it.
struct Net {
  int D = 0, G = 0;  // state (= the flat observation) and goal sizes
  int Z = 0;         // latent size; 0: no bottleneck (the actor reads [h, g])
  float min_logvar = -10.f, max_logvar = 4.f;
  Stack encoder;     // [h, g] -> [mu, logvar] (the last layer is linear)
  Stack prior;       // h -> [mu_q, logvar_q]; empty: q = N(0, I)
  Stack actor;       // [h, z] (or [h, g]) -> features
  Layer logits;      // out = sum(nvec), or 0 without discrete components
  Layer mean;        // out = box size, or 0
  const float* log_std = nullptr;
  float* g_log_std = nullptr;
  std::vector<int> nvec;
  Stack critic;      // critic input -> V (the last layer is the linear value layer, out 1)
  int agents = 1;    // agents per instance (rows are instance-major)
  bool central = false;
  int critic_in() const { return (D + G) * (central ? agents : 1); }
  int actor_in() const { return D + (Z > 0 ? Z : G); }
};

struct Coefficients {
  double value = 0.5, entropy = 0.01, beta = 0.0;
};

// Means over the rollout's rows, as a2c.cpp reports them.
struct Losses {
  double policy = 0, value = 0, entropy = 0, kl = 0, total = 0;
};

// The rollout's rows and activations, and the update's scratch. Rows are step-major (t * N + row).
class Workspace {
 public:
  // Starts a rollout of `steps` x `rows` (buffers are reused across updates).
  void Begin(const Net& net, int steps, int rows);

  // Step t: acts on rows (obs [N, D], goal [N, G]) and keeps what the update needs. eps [N, Z]:
  // the bottleneck noise; uniforms [N, K]: one draw in [0, 1) per discrete component (inverse-CDF
  // sampling); gauss [N, box]: standard normals for the Gaussian head. Writes the sampled actions
  // (discrete [N, K], continuous [N, box], unclamped) and the per-row KL [N]. Returns false when
  // the policy's log-probabilities or continuous actions are not finite (nothing is sampled then).
  bool Act(const Net& net, int t, const float* obs, const float* goal, const float* eps, const float* uniforms,
           const float* gauss, int32_t* discrete, float* continuous, float* kl);

  // Rows (obs [n, D], goal [n, G]; n a multiple of the agents) whose value the update needs without
  // a gradient: the final observations of truncated episodes. Returns the first one's index.
  int AddExtra(const Net& net, const float* obs, const float* goal, int n);

  // The critic on the rollout's rows, the next observation's N rows (obs, goal) and the extra rows,
  // in that order: values [T*N + N + extra]. Keeps the activations for Backward.
  const float* Values(const Net& net, const float* next_obs, const float* next_goal);

  // Writes d L / d parameter into the gradient buffers (every parameter of `net`; the caller
  // zeroes the others) for returns [T*N]. Call after Values.
  Losses Backward(const Net& net, const float* returns, const Coefficients& c);

 private:
  int T_ = 0, N_ = 0, R_ = 0, extra_ = 0, K_ = 0, L_ = 0, B_ = 0;
  std::vector<float> hg_, hz_, eps_, logp_, prob_, mean_, cont_, kl_, extra_hg_, critic_x_;
  std::vector<int32_t> disc_;
  std::vector<std::vector<float>> enc_, prior_, actor_, critic_;  // per layer outputs, all rows
  std::vector<float> adv_, dy_, dx_, dhead_, dmean_, dxin_, dst_, dq_;  // scratch of Values and Backward
};

}  // namespace infobot::agents::fused
