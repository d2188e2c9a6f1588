// scenarios/random_policy.h — uniform random actions over a scenario's declared spaces
// (Space::Sample: discrete components uniform over [0, n), boxes uniform over [low, high], [-1, 1]
// where a bound is infinite), from the policy's own generator. Used by the random agent (agents/random.h) and `render`.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "scenarios/vector_env.h"

namespace infobot::scenarios {

class RandomPolicy {
 public:
  RandomPolicy(const ScenarioInfo& info, uint64_t seed);
  // Writes actions for every instance of `env`.
  void Act(VectorEnv& env);
  // Writes one instance's actions (discrete_size ints, continuous_size floats).
  void Act(int32_t* discrete, float* continuous);
  // The generator's state (for checkpoints).
  void GetState(uint64_t out[4]) const { rng_.GetState(out); }
  void SetState(const uint64_t in[4]) { rng_.SetState(in); }

 private:
  Rng rng_;
  std::vector<AgentSpec> agents_;
  int discrete_size_ = 0, continuous_size_ = 0;
};

}  // namespace infobot::scenarios
