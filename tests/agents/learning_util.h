// tests/agents/learning_util.h — shared set-up of the learning tests: a seeded tmaze, a policy,
// greedy evaluation of success.
#pragma once

#include <memory>

#include "agents/a2c.h"
#include "agents/policy.h"
#include "agents/trainer.h"
#include "scenarios/vector_env.h"

namespace infobot::testing {

inline agents::NetworkShape ShapeOf(const scenarios::VectorEnv& env) {
  scenarios::VectorEnv& e = const_cast<scenarios::VectorEnv&>(env);
  return agents::EnvTensors(e).shape();
}

// Success rate of the policy's mode action (bottleneck mean) over `episodes` fresh episodes.
inline double GreedySuccess(agents::Policy policy, scenarios::ScenarioPtr s, int episodes, uint64_t seed) {
  torch::NoGradGuard no_grad;
  scenarios::VectorEnv env(s, episodes, seed, 1000);
  agents::EnvTensors io(env);
  env.Reset();
  std::vector<int> done(episodes, 0), success(episodes, 0);
  torch::Tensor hidden;
  if (policy->recurrent()) hidden = torch::zeros({episodes, policy->hidden_size()});
  for (int t = 0; t < s->info().max_episode_steps; ++t) {
    auto out = policy->forward(io.Obs(), io.Goal(), hidden, torch::Tensor());
    torch::Tensor d, c;
    out.dist.Mode(&d, &c);
    hidden = out.hidden;
    io.WriteActions(d, c);
    env.Step();
    for (int i = 0; i < episodes; ++i)
      if (!done[i] && env.episode_done()[i]) {
        done[i] = 1;
        success[i] = env.episode_metrics()[i * env.info().metric_names.size()] > 0.5f;
      }
  }
  int n = 0;
  for (int v : success) n += v;
  return static_cast<double>(n) / episodes;
}

// A2C on a seeded tmaze batch with the default network (the trainer, checkpoint and bonus tests).
struct TmazeA2C {
  explicit TmazeA2C(uint64_t seed, int envs = 8) : s(scenarios::MakeScenario("gridworld/tmaze")), env(s, envs, seed) {
    torch::manual_seed(seed);
    policy = agents::Policy(ShapeOf(env), agents::NetworkOptions{});
    agents::A2COptions o;
    o.common.seed = seed;
    a2c = std::make_unique<agents::A2C>(env, policy, o);
  }
  scenarios::ScenarioPtr s;
  scenarios::VectorEnv env;
  agents::Policy policy{nullptr};
  std::unique_ptr<agents::A2C> a2c;
};

}  // namespace infobot::testing
