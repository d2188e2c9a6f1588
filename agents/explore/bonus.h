// agents/explore/bonus.h — the one interface of the exploration bonuses: count.h, infobot.h,
// icm.h, rnd.h, vime.h (their parameter tables: bonus_specs.cpp; made by make_bonus.h).
//
// A trainer calls Reward() once per rollout step, after the environment stepped, with that step's
// transitions, and adds the result to the environment reward; then Update() once per update,
// after the rollout (a learned bonus trains its own networks there, in its own optimiser, on the
// transitions Reward() saw; no gradient ever reaches the policy). Everything that determines the
// bonus's next values (visit counts, networks, optimiser moments, running statistics, its random
// generator, a replay pool) is its state: the trainer writes it into the run's checkpoint
// (agents/checkpoint.cpp) between updates, so a resumed run continues the exact trajectory.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "agents/pch.h"

namespace infobot::agents {

// One rollout step of N rows (rows as env_tensors.h: instance-major, agent-minor). Every tensor
// is the trainer's copy; a bonus may keep it.
struct Transition {
  torch::Tensor obs;       // [N, obs_shape...] the observations the actions were taken from (raw)
  torch::Tensor goal;      // [N, G] the goal rows (the scenario's or agent.goal's; before a comm gate filters them; G may be 0)
  torch::Tensor discrete;  // [N, K] int64 the discrete actions taken (K may be 0)
  torch::Tensor box;       // [N, D] float the continuous actions applied (D may be 0)
  torch::Tensor next_obs;  // [N, obs_shape...] the observations they led to (the final one at an episode's end)
  torch::Tensor done;      // [N] float 1 where the episode ended on this step
  // [N] int64: each row's index among the trainer's rows (0..N-1 when every row is handed over;
  // REINFORCE hands over only the rows whose episode is still running): a bonus with per-row
  // state (RND's intrinsic returns) keys it by these.
  torch::Tensor rows;
};

class Bonus {
 public:
  virtual ~Bonus() = default;
  // The name in checkpoints and metadata: the "type" of agent.bonus ("count", "icm").
  virtual std::string name() const = 0;
  // [N] float: each row's bonus for this step; counts the visit / records the transition.
  virtual torch::Tensor Reward(const Transition& step) = 0;
  // Once per trainer update, after the rollout: trains what the bonus learns (a no-op for the
  // counting ones).
  virtual void Update() {}
  // The named statistics of the last rollout and Update (bonus_specs.h: BonusSpec::stats).
  virtual std::vector<std::pair<std::string, double>> Stats() const { return {}; }
  // The state, into and out of a checkpoint's archive. Load throws RuntimeError on a state that
  // does not fit this bonus (naming what does not fit).
  virtual void Save(torch::serialize::OutputArchive& archive) const = 0;
  virtual void Load(torch::serialize::InputArchive& archive) = 0;
};

}  // namespace infobot::agents
