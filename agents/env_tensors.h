// agents/env_tensors.h — the bridge between a VectorEnv's float buffers and LibTorch tensors, and
// the finished-episode records the trainers keep.
//
// Multi-agent scenarios are trained with parameter sharing: the B instances x A agents become
// N = B*A rows of one batch, instance-major and agent-minor (all agents must then declare the same
// spaces).
#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include "agents/pch.h"
#include "agents/policy.h"
#include "scenarios/vector_env.h"

namespace infobot::agents {

// Finished episodes, as the VectorEnv reports them.
struct EpisodeRecord {
  float ret = 0;
  int length = 0;
  std::vector<float> metrics;
};

// Appends the episodes that ended on `env`'s last step to `log`, keeping its last `window`;
// `count` counts every finished episode.
void CollectEpisodes(const scenarios::VectorEnv& env, std::deque<EpisodeRecord>* log, size_t window, int64_t* count);

// Tensors <-> VectorEnv buffers, rows = instance-major, agent-minor.
class EnvTensors {
 public:
  explicit EnvTensors(scenarios::VectorEnv& env);
  int rows() const { return rows_; }
  const NetworkShape& shape() const { return shape_; }
  torch::Tensor Obs() const;        // [N, obs_shape...]
  torch::Tensor Goal() const;       // [N, G]
  torch::Tensor FinalObs() const;   // last observation of the episodes that ended on this step
  torch::Tensor FinalGoal() const;
  // [N, obs_shape...] after a step: the observation each row's action led to (FinalObs() where
  // the episode ended on this step, Obs() elsewhere): the successor s' of an exploration bonus.
  torch::Tensor NextObs() const;
  // [N, K] int64: the discrete actions of the last step (K = the components; [N, 0] without).
  torch::Tensor DiscreteActions() const;
  // [N, D] float: the continuous actions the last step applied (after clipping to the box).
  torch::Tensor ContinuousActions() const;
  torch::Tensor Reward() const;     // [N]
  torch::Tensor Terminated() const; // [N] float 0/1 (instance flag repeated per agent)
  torch::Tensor Truncated() const;
  // [N] 1 where the time limit alone ended the episode (VectorEnv::TimeLimitEnd): the rows whose
  // final observation's value is bootstrapped.
  torch::Tensor TimeLimitEnd() const;
  torch::Tensor Done() const;       // terminated or truncated
  torch::Tensor Labels() const;     // [N, L] int64: the scenario's labels of each row's current state (-1: none)
  void WriteActions(const torch::Tensor& discrete, const torch::Tensor& continuous);
  // Appends the episodes that ended on the last step.
  void CollectEpisodes(std::deque<EpisodeRecord>* log, size_t window, int64_t* count) const;
  scenarios::VectorEnv& env() { return env_; }

 private:
  torch::Tensor Rows(const float* data, int per_agent_size) const;
  torch::Tensor ObsRows(const float* data) const;  // [N, obs_shape...] from an observation buffer
  scenarios::VectorEnv& env_;
  NetworkShape shape_;
  int agents_, rows_;
};

}  // namespace infobot::agents
