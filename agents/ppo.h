// agents/ppo.h — proximal policy optimisation (clipped surrogate, GAE, epochs of minibatches).
// Defaults are the MuJoCo ones users know: 2048 steps, lr 3e-4, 10 epochs, 32 minibatches,
// clip 0.2, GAE lambda 0.95, gamma 0.99 (Adam eps 1e-5, advantages normalised per minibatch).
// Feedforward policies draw minibatches of samples; recurrent ones minibatches of env rows, whole
// sequences, so the recurrent state is rebuilt exactly as in the rollout.
#pragma once

#include "agents/trainer.h"

namespace infobot::agents {

class PPO : public Trainer {
 public:
  PPO(scenarios::VectorEnv& env, Policy policy, const PPOOptions& options);
  std::string algorithm() const override { return "ppo"; }
  UpdateStats Update() override;

 private:
  PPOOptions options_;
};

}  // namespace infobot::agents
