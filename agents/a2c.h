// agents/a2c.h — synchronous advantage actor-critic (A2C), pytorch-a2c-ppo-acktr's defaults:
// n-step 5 rollouts over many envs, RMSProp lr 7e-4 (alpha 0.99, eps 1e-5), gamma 0.99,
// entropy 0.01, value 0.5, grad norm 0.5. With the bottleneck's KL in the objective (trainer.h).
//
// One loop (a2c.cpp, Update): rollout, n-step returns, one clipped RMSProp step on the flat
// parameter buffer. What the loop asks of the network goes through a Backend, chosen once:
//   kernels   (a2c_kernels.cpp) the raw-buffer kernels of agents/kernels/: the forward pass keeps
//             its activations and the loss is back-propagated by hand. The implementation for
//             the mlp and cnn bodies (with or without a goal provider), several times faster
//             than LibTorch for these small networks.
//   autograd  (a2c_autograd.cpp) LibTorch's forward pass and autograd: the gru body, the
//             instruction encoder (agents/instruction.h), the goal filter, comm/'s update
//             extension, and agent.fast = false. The tests hold the
//             kernels to it (tests/agents/a2c_kernels_test.cpp).
// The loss, with A = R - V over the rollout's rows:
//   L = -mean(A.detach * log pi(a)) + value_coef * mean(A^2) - entropy_coef * mean(H) + beta * mean(KL)
#pragma once

#include <memory>
#include <vector>

#include "agents/kernels/workspace.h"
#include "agents/trainer.h"

namespace infobot::agents {

class A2C : public Trainer {
 public:
  A2C(scenarios::VectorEnv& env, Policy policy, const A2COptions& options);
  ~A2C() override;
  std::string algorithm() const override { return "a2c"; }
  UpdateStats Update() override;
  // Whether the updates run on the kernel backend: the mlp or cnn body with the kernels chosen
  // (PolicyImpl::kernels, the run's agent.fast), and neither the goal filter nor an update
  // extension. Decided at the first update (which those are set before) and kept.
  bool UsesKernels() const;

  // What the loop asks of the network. Rows: N = instances x agents, instance-major.
  class Backend {
   public:
    virtual ~Backend() = default;
    // Before a rollout of `steps` steps from the environment's current observation.
    virtual void Begin(int steps) = 0;
    // Step t: acts on the current observation, writing the environment's action buffers (the box
    // part clamped to finite bounds), and the bottleneck's KL per row into kl [N].
    virtual void Act(int t, float* kl) = 0;
    // After environment step t, when some instance's episode ended by the time limit alone
    // (VectorEnv::TimeLimitEnd): the value of its final observation will be bootstrapped.
    virtual void Truncated(int t) = 0;
    // After environment step t: done [N] (1 where the row's episode ended); the environment's
    // current observation is the next step's.
    virtual void Advance(int t, const float* done) = 0;
    // After the rollout: adds gamma * V(final observation) to the rewards [T*N] of the rows that
    // Truncated reported, and returns V of the next observation [N].
    virtual const float* Bootstrap(float* rewards, float gamma) = 0;
    // The loss's gradient for returns [T*N], written into the trainer's flat gradient buffer
    // (every entry: zeroed first); the loss terms' means. Extension terms go to stats.
    virtual kernels::Losses Gradients(const float* returns, UpdateStats* stats) = 0;
  };

 private:
  class KernelBackend;    // a2c_kernels.cpp
  class AutogradBackend;  // a2c_autograd.cpp
  static std::unique_ptr<Backend> MakeKernelBackend(A2C& a2c);
  static std::unique_ptr<Backend> MakeAutogradBackend(A2C& a2c);
  // Clips the flat gradient to max_grad_norm and takes one RMSProp step on the flat parameters,
  // in the optimiser's own state (so checkpoints hold it); refuses non-finite losses or norms.
  void ClipAndStep(const kernels::Losses& losses);

  A2COptions options_;
  std::unique_ptr<Backend> backend_;
  bool uses_kernels_ = false;  // backend_ is the kernel backend
  // The rollout, step-major (t * N + row): rewards (the environment's plus the bonus, then the
  // bootstraps), done flags, the bottleneck's KL; and the n-step returns.
  std::vector<float> rewards_, dones_, kl_, returns_;
};

}  // namespace infobot::agents
