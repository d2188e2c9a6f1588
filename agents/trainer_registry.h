// agents/trainer_registry.h — the torch half of the algorithm registry (algorithm.h): each
// algorithm's file registers the factory that builds it, under the name its spec registered.
//
//   INFOBOT_REGISTER_TRAINER(kA2C, "a2c", [](const AgentContext& c) { ... });
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "agents/agent.h"
#include "agents/options.h"

namespace infobot::agents {

// What a factory builds an agent from. The environment outlives the agent; the agent resets it.
struct AgentContext {
  scenarios::VectorEnv& env;
  const AgentConfig& config;
  uint64_t seed;
};

using TrainerFactory = std::function<std::unique_ptr<Agent>(const AgentContext&)>;

class TrainerRegistry {
 public:
  static TrainerRegistry& Get();
  bool Add(std::string name, TrainerFactory make);  // true (for static registration); duplicates abort
  const TrainerFactory* Find(const std::string& name) const;

 private:
  std::vector<std::pair<std::string, TrainerFactory>> factories_;
};

// The run's agent: config.algorithm's factory (an algorithm whose spec is registered but whose
// trainer is not linked is an internal error naming it).
std::unique_ptr<Agent> MakeAgent(scenarios::VectorEnv& env, const AgentConfig& config, uint64_t seed);

// The policy a learner starts from: LibTorch's generator seeded with `seed` first, so a seed gives
// the same initial weights in every process; `kernels` is agent.fast (PolicyImpl).
Policy MakePolicy(const scenarios::VectorEnv& env, const AgentConfig& config, uint64_t seed);

}  // namespace infobot::agents

#define INFOBOT_REGISTER_TRAINER(var, name, factory) \
  static const bool var = ::infobot::agents::TrainerRegistry::Get().Add(name, factory)
