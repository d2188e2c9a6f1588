// agents/random.h — the random agent: uniform actions over the declared spaces (Space::Sample,
// scenarios/random_policy.h), the floor every results table starts from. An ordinary registered
// algorithm (random_spec.cpp): it trains (one step of every instance per update, nothing learnt),
// checkpoints (its generator, the environments, the counters and the episode window, so a resumed
// run continues exactly) and evaluates like the learners; it has no network, so no KL.
#pragma once

#include <deque>

#include "agents/agent.h"
#include "scenarios/random_policy.h"

namespace infobot::agents {

class RandomAgent : public Agent {
 public:
  // Resets `env`. Actions come from a generator seeded from SeedFor(seed, 2^30).
  RandomAgent(scenarios::VectorEnv& env, uint64_t seed);
  std::string algorithm() const override { return "random"; }
  UpdateStats Update() override;
  int64_t env_steps() const override { return env_steps_; }
  int64_t updates() const override { return updates_; }
  const std::deque<EpisodeRecord>& episodes() const override { return episode_log_; }
  void SaveCheckpoint(const std::string& path) const override;
  void LoadCheckpoint(const std::string& path) override;
  // options.episodes episodes on instances seeded apart (1,000,000 + i), actions from a generator
  // seeded from SeedFor(options.seed, 77); greedy and the filter do not apply.
  EvalResult Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const override;

  static constexpr int kWindow = 100;  // episodes averaged in the reported statistics

 private:
  Json Metadata() const;

  scenarios::VectorEnv& env_;
  scenarios::RandomPolicy policy_;
  int64_t env_steps_ = 0, updates_ = 0, episodes_ = 0;
  std::deque<EpisodeRecord> episode_log_;
};

}  // namespace infobot::agents
