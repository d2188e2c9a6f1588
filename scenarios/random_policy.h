// runner/random_policy.h — uniform random actions over a scenario's declared spaces
// (discrete components uniform over [0, n), boxes uniform over [low, high], [-1, 1] where a bound
// is infinite), from the policy's own generator. Used by the "random" algorithm and by `render`.
#pragma once

#include <cstdint>
#include <utility>
#include <vector>

#include "core/rng.h"
#include "scenarios/vector_env.h"

namespace infobot::runner {

class RandomPolicy {
 public:
  RandomPolicy(const scenarios::ScenarioInfo& info, uint64_t seed);
  // Writes actions for every instance of `env`.
  void Act(scenarios::VectorEnv& env);
  // Writes one instance's actions (discrete_size ints, continuous_size floats).
  void Act(int32_t* discrete, float* continuous);

 private:
  Rng rng_;
  std::vector<int32_t> nvec_;
  std::vector<std::pair<float, float>> bounds_;
};

}  // namespace infobot::runner
