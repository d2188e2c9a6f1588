// agents/a2c.h — synchronous advantage actor-critic (A2C), pytorch-a2c-ppo-acktr's defaults:
// n-step 5 rollouts over many envs, RMSProp lr 7e-4 (alpha 0.99, eps 1e-5), gamma 0.99,
// entropy 0.01, value 0.5, grad norm 0.5. With the bottleneck's KL in the objective (trainer.h).
#pragma once

#include "agents/fused_a2c.h"
#include "agents/trainer.h"

namespace infobot::agents {

class A2C : public Trainer {
 public:
  A2C(scenarios::VectorEnv& env, Policy policy, const A2COptions& options);
  std::string algorithm() const override { return "a2c"; }
  UpdateStats Update() override;
  // Whether the next Update takes the fused path (fused_a2c.h): the mlp body with the raw-kernel
  // path chosen (PolicyImpl::kernels, the run's agent.fast), and none of the goal filter, goal provider, differentiable
  // messages, goal prediction or positive signalling. Same algorithm and loss either way.
  bool Fusable() const;

 private:
  // Update() on raw buffers: rollout, returns and the hand-written backward pass (fused_a2c.h).
  UpdateStats FusedUpdate();
  // Standard normals / uniforms in [0, 1) from the trainer's generator (checkpointed with it).
  void Normals(float* out, int n);
  void Uniforms(float* out, int n);

  A2COptions options_;
  fused::Workspace fused_;
  std::vector<float> eps_, uniforms_, gauss_, rewards_, dones_, kl_, returns_;
};

}  // namespace infobot::agents
