// scenarios/vector_env.h — B instances of one scenario stepped at once into preallocated buffers.
//
// Buffers are row-major [instance][agent-slice]; all are allocated in the constructor and Step()
// allocates nothing. The caller writes actions into discrete_actions() / continuous_actions(),
// calls Step(), and reads obs(), goal(), reward(), terminated(), truncated().
//
// Auto-reset rule (same-step, as Stable-Baselines3 and EnvPool's "same step" mode): when an
// instance's episode ends on step t (terminated, or truncated at max_episode_steps), the buffers
// hold that step's reward, terminated and truncated flags; obs()/goal() already hold the FIRST
// observation of the next episode, and final_obs()/final_goal() hold the last observation of the
// ended episode (for bootstrapping a truncated episode). episode_done() marks the instances whose
// episode ended on this step, with episode_return() (sum of rewards, mean over agents),
// episode_length() and episode_metrics() describing the ended episode.
//
// Gymnasium's (and MiniGrid's) convention: truncated is set whenever the step reaches the episode
// limit, so an episode that terminates on its last allowed step is terminated AND truncated.
// Learners bootstrap from final_obs() only where the time limit alone ended the episode
// (TimeLimitEnd: truncated and not terminated).
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "scenarios/scenario.h"

namespace infobot::scenarios {

class VectorEnv {
 public:
  // Instance i is seeded with SeedFor(seed, first_index + i): instance i of a batch equals a
  // single-instance VectorEnv built with first_index = i.
  VectorEnv(ScenarioPtr scenario, int num_envs, uint64_t seed, int first_index = 0);

  void Reset();  // resets every instance
  void Step();   // checks actions against the spaces (RuntimeError naming instance and agent)

  const Scenario& scenario() const { return *scenario_; }
  const ScenarioInfo& info() const { return scenario_->info(); }
  int num_envs() const { return num_envs_; }

  int32_t* discrete_actions() { return discrete_actions_.data(); }
  float* continuous_actions() { return continuous_actions_.data(); }
  // Optional delivery mask [B][listener][speaker]; all ones by default (see EnvIO::delivery).
  uint8_t* delivery() { return delivery_.data(); }
  // Zeroes the whole delivery mask: every message withheld (the no-communication setting).
  void WithholdMessages() { std::fill(delivery_.begin(), delivery_.end(), 0); }
  const float* obs() const { return obs_.data(); }
  const float* goal() const { return goal_.data(); }
  const float* final_obs() const { return final_obs_.data(); }
  const float* final_goal() const { return final_goal_.data(); }
  const float* reward() const { return reward_.data(); }          // [B][agents]
  const uint8_t* terminated() const { return terminated_.data(); }
  const uint8_t* truncated() const { return truncated_.data(); }
  // Instance i's episode ended on this step by the time limit alone: the value of final_obs()
  // is bootstrapped there, never where the episode terminated.
  bool TimeLimitEnd(int i) const { return truncated_[i] != 0 && terminated_[i] == 0; }
  const uint8_t* episode_done() const { return episode_done_.data(); }
  const float* episode_return() const { return episode_return_.data(); }
  const int32_t* episode_length() const { return episode_length_.data(); }
  const float* episode_metrics() const { return episode_metrics_.data(); }  // [B][metrics]
  const int32_t* elapsed_steps() const { return elapsed_.data(); }         // steps into the current episode
  const int32_t* labels() const { return labels_.data(); }  // [B][agents][labels] of the current state

  // Every instance's state and the batch's own buffers, for checkpoints; LoadState continues the
  // exact trajectory. A state from another scenario or batch size, or with a value out of range
  // (a damaged checkpoint: Env::LoadState validates each field), is a RuntimeError naming it.
  std::vector<uint8_t> SaveState() const;
  void LoadState(const std::vector<uint8_t>& bytes);
  // Instance i (for scenario-specific probes such as the decision-state map).
  const Env& env(int i) const { return *envs_[i]; }

 private:
  // After LoadState: the batch buffers are finite, step counts below the limit, labels in range.
  void CheckLoadedBuffers() const;
  EnvIO IO(int i);
  void CheckActions(int i) const;

  ScenarioPtr scenario_;
  int num_envs_;
  std::vector<std::unique_ptr<Env>> envs_;
  int obs_n_, goal_n_, disc_n_, cont_n_, agents_n_, metric_n_;
  std::vector<int32_t> discrete_actions_;
  std::vector<float> continuous_actions_;
  std::vector<uint8_t> delivery_;
  std::vector<float> obs_, goal_, final_obs_, final_goal_, reward_;
  std::vector<uint8_t> terminated_, truncated_, episode_done_;
  std::vector<float> running_return_, episode_return_, metrics_, episode_metrics_;
  std::vector<int32_t> elapsed_, episode_length_, labels_;
  int label_n_ = 0;
};

}  // namespace infobot::scenarios
