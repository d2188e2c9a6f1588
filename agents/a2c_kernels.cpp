// agents/a2c_kernels.cpp — A2C's kernel backend (a2c.h): the mlp and cnn policies on the raw-buffer
// kernels of agents/kernels/, with the goal provider's goal (agent.goal) where one is set. The rollout's forward passes keep their activations in a kernels::Workspace
// and the loss is back-propagated through them by hand; the random numbers (bottleneck noise,
// one uniform per discrete component, Gaussian noise) come from the trainer's generator, so a
// checkpoint continues the same draws.
#include <ATen/CPUGeneratorImpl.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "agents/a2c.h"

namespace infobot::agents {

class A2C::KernelBackend : public A2C::Backend {
 public:
  explicit KernelBackend(A2C& a2c) : a2c_(a2c) {}

  void Begin(int steps) override {
    INFOBOT_CHECK(a2c_.policy_->KernelLayout(&net_));  // rebuilt: a loaded checkpoint moves the storage
    T_ = steps;
    N_ = a2c_.io_.rows();
    const int K = static_cast<int>(net_.nvec.size()), B = net_.mean.out;
    ws_.Begin(net_, T_, N_);
    eps_.resize(static_cast<size_t>(N_) * net_.Z);
    uniforms_.resize(static_cast<size_t>(N_) * K);
    gauss_.resize(static_cast<size_t>(N_) * B);
    truncated_.clear();
    obs0_ = a2c_.obs_.reshape({N_, -1}).to(torch::kFloat32).contiguous();
    goal0_ = a2c_.goal_.to(torch::kFloat32).contiguous();
    obs_ = obs0_.data_ptr<float>();
    goal_ = net_.G > 0 ? goal0_.data_ptr<float>() : nullptr;
  }

  void Act(int t, float* kl) override {
    scenarios::VectorEnv& env = a2c_.env_;
    const int K = static_cast<int>(net_.nvec.size()), B = net_.mean.out;
    Normals(eps_.data(), N_ * net_.Z);
    Uniforms(uniforms_.data(), N_ * K);
    Normals(gauss_.data(), N_ * B);
    ws_.Forward(net_, t, obs_, goal_, eps_.data());
    float* cont = B > 0 ? env.continuous_actions() : nullptr;
    if (!ws_.Sample(net_, t, uniforms_.data(), gauss_.data(), env.discrete_actions(), cont))
      a2c_.CheckFinite(torch::tensor(NAN), "the policy's action probabilities");
    const auto& box = env.info().agents[0].continuous_actions;
    if (B > 0 && std::isfinite(box.low()) && std::isfinite(box.high()))
      for (int i = 0; i < N_ * B; ++i) cont[i] = std::clamp(cont[i], box.low(), box.high());
    std::copy(ws_.kl(t), ws_.kl(t) + N_, kl);
  }

  void Truncated(int t) override {
    const scenarios::VectorEnv& env = a2c_.env_;
    const int A = env.info().num_agents(), X = net_.obs_in(), G = net_.G;
    const float* final_goal = G > 0 ? env.final_goal() : nullptr;
    if (G > 0 && a2c_.goal_provider_) {  // the provider's goal, the same for every row
      provided_final_ = a2c_.CurrentFinalGoal().to(torch::kFloat32).contiguous();
      final_goal = provided_final_.data_ptr<float>();
    }
    for (int e = 0; e < env.num_envs(); ++e)
      if (env.TimeLimitEnd(e)) {
        const float* obs = env.final_obs() + static_cast<size_t>(e) * A * X;
        const float* goal = G > 0 ? final_goal + static_cast<size_t>(e) * A * G : nullptr;
        truncated_.emplace_back(t * N_ + e * A, ws_.AddExtra(net_, obs, goal, A));
      }
  }

  void Advance(int, const float*) override {
    obs_ = a2c_.env_.obs();
    goal_ = net_.G > 0 ? a2c_.env_.goal() : nullptr;
    if (a2c_.goal_provider_) {  // as the autograd backend: the new states into the buffer, its goal
      a2c_.goal_provider_->Add(a2c_.io_.Obs(), a2c_.env_steps_);
      provided_ = a2c_.CurrentGoal().to(torch::kFloat32).contiguous();
      goal_ = net_.G > 0 ? provided_.data_ptr<float>() : nullptr;
    }
  }

  const float* Bootstrap(float* rewards, float gamma) override {
    const float* V = ws_.Values(net_, obs_, goal_);
    const size_t first_extra = static_cast<size_t>(T_) * N_ + N_;
    const int A = a2c_.env_.info().num_agents();
    for (const auto& [row, extra] : truncated_)
      for (int k = 0; k < A; ++k) rewards[row + k] += gamma * V[first_extra + extra + k];
    a2c_.obs_ = a2c_.io_.Obs();  // the trainer's tensors follow the environment again
    a2c_.goal_ = a2c_.CurrentGoal();
    return V + static_cast<size_t>(T_) * N_;
  }

  kernels::Losses Gradients(const float* returns, UpdateStats*) override {
    float* grads = a2c_.flat_grads_.data_ptr<float>();
    std::fill(grads, grads + a2c_.flat_grads_.numel(), 0.f);
    const CommonOptions& c = a2c_.common_;
    return ws_.Backward(net_, returns, {c.value_coef, c.entropy_coef, a2c_.Beta()});
  }

 private:
  // Uniforms in [0, 1) (24 random bits each) from the trainer's generator.
  void Uniforms(float* out, int n) {
    auto* g = at::check_generator<at::CPUGeneratorImpl>(a2c_.gen_);
    std::lock_guard<std::mutex> lock(a2c_.gen_.mutex());
    for (int i = 0; i < n; ++i) out[i] = static_cast<float>(g->random() >> 8) * (1.f / 16777216.f);
  }
  // Standard normals by Marsaglia's polar method (two per accepted pair), same generator.
  void Normals(float* out, int n) {
    auto* g = at::check_generator<at::CPUGeneratorImpl>(a2c_.gen_);
    std::lock_guard<std::mutex> lock(a2c_.gen_.mutex());
    for (int i = 0; i < n; i += 2) {
      float u, v, s;
      do {
        u = static_cast<float>(g->random() >> 8) * (2.f / 16777216.f) - 1.f;
        v = static_cast<float>(g->random() >> 8) * (2.f / 16777216.f) - 1.f;
        s = u * u + v * v;
      } while (s >= 1.f || s == 0.f);
      const float f = std::sqrt(-2.f * std::log(s) / s);
      out[i] = u * f;
      if (i + 1 < n) out[i + 1] = v * f;
    }
  }

  A2C& a2c_;
  kernels::Net net_;
  kernels::Workspace ws_;
  int T_ = 0, N_ = 0;
  // Step noise: eps [N, Z], uniforms [N, K], gauss [N, box] (Act's draws, reused each step).
  std::vector<float> eps_, uniforms_, gauss_;
  std::vector<std::pair<int, int>> truncated_;  // (rollout row of the instance's first agent, its first extra row)
  torch::Tensor obs0_, goal0_;                  // the rollout's first observation, as floats
  torch::Tensor provided_, provided_final_;     // the goal provider's goal [N, G] for goal_ and Truncated
  const float* obs_ = nullptr;                  // the current observation [N, D] and goal [N, G]
  const float* goal_ = nullptr;
};

std::unique_ptr<A2C::Backend> A2C::MakeKernelBackend(A2C& a2c) { return std::make_unique<KernelBackend>(a2c); }

}  // namespace infobot::agents
