// runner/random_policy.cpp — see random_policy.h.
#include "runner/random_policy.h"

#include <cmath>

namespace infobot::runner {

RandomPolicy::RandomPolicy(const scenarios::ScenarioInfo& info, uint64_t seed) : rng_(seed) {
  for (const auto& a : info.agents)
    for (int32_t n : a.discrete_actions.nvec()) nvec_.push_back(n);
  for (const auto& a : info.agents)
    for (int k = 0; k < a.continuous_actions.size(); ++k) {
      const float lo = std::isfinite(a.continuous_actions.low()) ? a.continuous_actions.low() : -1.f;
      const float hi = std::isfinite(a.continuous_actions.high()) ? a.continuous_actions.high() : 1.f;
      bounds_.emplace_back(lo, hi);
    }
}

void RandomPolicy::Act(scenarios::VectorEnv& env) {
  for (int i = 0; i < env.num_envs(); ++i)
    Act(env.discrete_actions() + static_cast<size_t>(i) * nvec_.size(),
        env.continuous_actions() + static_cast<size_t>(i) * bounds_.size());
}

void RandomPolicy::Act(int32_t* d, float* c) {
  for (size_t k = 0; k < nvec_.size(); ++k) d[k] = static_cast<int32_t>(rng_.UniformInt(static_cast<uint32_t>(nvec_[k])));
  for (size_t k = 0; k < bounds_.size(); ++k) c[k] = static_cast<float>(rng_.Uniform(bounds_[k].first, bounds_[k].second));
}

}  // namespace infobot::runner
