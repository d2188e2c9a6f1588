// agents/reinforce.h — REINFORCE with the paper's update (InfoBot eq. for the policy gradient):
//   R~_t * grad log pi(a_t | s_t, g) - beta * grad KL_t,   R~_t = sum_u gamma^(u-t) (r_u - beta * KL_u).
// Each update resets the envs and runs every instance to the end of one episode (complete
// Monte-Carlo returns; steps after an instance's end are masked out and not counted). A learned
// value baseline (on by default; "baseline": "none" turns it off) reduces the variance without
// biasing the gradient. Adam, lr 1e-3.
#pragma once

#include "agents/trainer.h"

namespace infobot::agents {

class Reinforce : public Trainer {
 public:
  Reinforce(scenarios::VectorEnv& env, Policy policy, const ReinforceOptions& options);
  std::string algorithm() const override { return "reinforce"; }
  UpdateStats Update() override;

 private:
  ReinforceOptions options_;
};

}  // namespace infobot::agents
