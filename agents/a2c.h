// agents/a2c.h — synchronous advantage actor-critic (A2C), pytorch-a2c-ppo-acktr's defaults:
// n-step 5 rollouts over many envs, RMSProp lr 7e-4 (alpha 0.99, eps 1e-5), gamma 0.99,
// entropy 0.01, value 0.5, grad norm 0.5. With the bottleneck's KL in the objective (trainer.h).
#pragma once

#include "agents/trainer.h"

namespace infobot::agents {

class A2C : public Trainer {
 public:
  A2C(scenarios::VectorEnv& env, Policy policy, const A2COptions& options);
  std::string algorithm() const override { return "a2c"; }
  UpdateStats Update() override;

 private:
  A2COptions options_;
};

}  // namespace infobot::agents
