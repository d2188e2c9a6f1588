// agents/explore/bonus.h — the one interface of the exploration bonuses (count.h, infobot.h).
//
// A bonus is added to the environment reward of every rollout step. Everything that determines
// its next value (visit counts, a learned model) is its state: the trainer writes it into the
// run's checkpoint (agents/checkpoint.cpp), so a resumed run continues the exact trajectory.
#pragma once

#include <string>

#include "agents/pch.h"

namespace infobot::agents {

class Bonus {
 public:
  virtual ~Bonus() = default;
  // The name in checkpoints and metadata ("count", "infobot_kl").
  virtual std::string name() const = 0;
  // obs: [N, obs_shape...] the observations the actions were taken from; goal: [N, G] (G may be
  // 0). Returns the bonus of each row, [N], and counts this visit (the state moves on).
  virtual torch::Tensor Reward(const torch::Tensor& obs, const torch::Tensor& goal) = 0;
  // The state, into and out of a checkpoint's archive. Load throws RuntimeError on a state that
  // does not fit this bonus.
  virtual void Save(torch::serialize::OutputArchive& archive) const = 0;
  virtual void Load(torch::serialize::InputArchive& archive) = 0;
};

}  // namespace infobot::agents
