// scenarios/random_policy.cpp — see random_policy.h.
#include "scenarios/random_policy.h"

#include <cmath>

namespace infobot::scenarios {

RandomPolicy::RandomPolicy(const ScenarioInfo& info, uint64_t seed)
    : rng_(seed), agents_(info.agents), discrete_size_(info.discrete_size()), continuous_size_(info.continuous_size()) {}

void RandomPolicy::Act(VectorEnv& env) {
  for (int i = 0; i < env.num_envs(); ++i)
    Act(env.discrete_actions() + static_cast<size_t>(i) * discrete_size_,
        env.continuous_actions() + static_cast<size_t>(i) * continuous_size_);
}

void RandomPolicy::Act(int32_t* d, float* c) {  // every agent's discrete part, then every agent's box
  for (const auto& a : agents_) {
    a.discrete_actions.Sample(rng_, d);
    d += a.discrete_actions.size();
  }
  for (const auto& a : agents_) {
    a.continuous_actions.Sample(rng_, c);
    c += a.continuous_actions.size();
  }
}

}  // namespace infobot::scenarios
