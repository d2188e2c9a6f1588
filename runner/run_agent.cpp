// runner/run_agent.cpp — see run_agent.h.
#include "runner/run_agent.h"

#include <algorithm>

#include "agents/algorithm.h"
#include "agents/env_tensors.h"
#include "agents/explore/make_bonus.h"
#include "agents/trainer.h"
#include "agents/trainer_registry.h"
#include "comm/gate.h"
#include "comm/losses.h"

namespace infobot::runner {

namespace {

int MessageBlocks(const scenarios::ScenarioPtr& s) { return s->info().agents[0].message_blocks; }

// The listener gate of the experiment on `scenario`, with its schedule in env steps.
std::shared_ptr<comm::MessageGate> Gate(const Experiment& e, const scenarios::ScenarioPtr& scenario) {
  const auto& c = e.agent.comm;
  const double budget = static_cast<double>(e.env_steps);
  return std::make_shared<comm::MessageGate>(MessageBlocks(scenario), c.tau, /*filter=*/true,
                                             static_cast<int64_t>(c.gate_warmup * budget),
                                             static_cast<int64_t>(c.tau_warmup * budget));
}

}  // namespace

bool Learns(const Experiment& e) { return agents::AlgorithmRegistry::Get().Find(e.agent.algorithm)->learns; }

bool MeasuresComm(const Experiment& e, const scenarios::ScenarioPtr& s) { return Learns(e) && MessageBlocks(s) > 0; }

bool AnalysesUtterances(const Experiment& e, const scenarios::ScenarioPtr& s) {
  if (!Learns(e) || s->info().label_names.empty()) return false;
  for (const auto& a : s->info().agents)
    if (a.utterance_component >= 0) return true;
  return false;
}

std::unique_ptr<agents::Agent> MakeRunAgent(const Experiment& e, uint64_t seed, scenarios::VectorEnv& env) {
  if (e.agent.comm.mode == "off") env.WithholdMessages();  // before the agent's first Reset
  auto agent = agents::MakeAgent(env, e.agent, seed);
  auto* t = dynamic_cast<agents::Trainer*>(agent.get());
  if (!t) {  // the loader refuses these settings for algorithms that do not learn
    agent->SetBudget(e.env_steps);
    return agent;
  }
  agent->SetBudget(e.env_steps);  // what the schedules (beta_warmup, the gate's warm-up) are fractions of
  const auto& c = e.agent.comm;
  if (c.mode == "gate") t->SetGoalFilter(Gate(e, e.scenario));
  t->SetExtension(comm::CommLosses::Make(*t, c));  // signalling, the differentiable channel, goal prediction
  // An infobot bonus's frozen network reads what this policy reads (with agent.goal: a state as the goal).
  const int64_t rows = static_cast<int64_t>(env.num_envs()) * env.info().num_agents();
  if (auto bonus = agents::MakeBonus(e.agent.bonus, t->policy()->shape(), rows, seed)) t->SetBonus(bonus);
  return agent;
}

agents::EvalOptions EvalOptionsFor(const Experiment& e, const scenarios::ScenarioPtr& s, uint64_t seed) {
  agents::EvalOptions o;
  o.episodes = e.eval_episodes;
  o.greedy = e.eval_greedy;
  o.seed = seed;
  o.withhold_messages = e.agent.comm.mode == "off";
  if (MeasuresComm(e, s)) {
    if (e.agent.comm.mode == "gate")
      o.filter = Gate(e, s);  // on the run's schedule: Agent::Evaluate sets its step
    else
      o.filter = std::make_shared<comm::MessageGate>(MessageBlocks(s), 0.0, /*filter=*/false);
  }
  return o;
}

}  // namespace infobot::runner
