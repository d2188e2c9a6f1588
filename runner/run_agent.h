// runner/run_agent.h — a run's agent, built from its experiment: the registered algorithm
// (agents/trainer_registry.h) with what the experiment adds around it — the communication setting
// (comm/), the exploration bonus (agents/explore/) — and the evaluation options that go with it.
// Shared by the run loop (train_run.cpp) and the checkpoint tools (checkpoint_tools.cpp).
#pragma once

#include <memory>

#include "agents/agent.h"
#include "runner/experiment.h"

namespace infobot::runner {

// Whether the experiment's algorithm learns (has a network, so a KL and losses to report).
bool Learns(const Experiment& e);

// The agent for `seed` on `env` (which it resets): MakeAgent, then for learners the listener gate,
// positive signalling, the differentiable channel, goal prediction and the bonus, as configured.
// With communication "off" the environment's delivery mask is zeroed first.
std::unique_ptr<agents::Agent> MakeRunAgent(const Experiment& e, uint64_t seed, scenarios::VectorEnv& env);

// Evaluation options on `scenario` for the experiment: episodes, greedy, the seed, messages
// withheld for communication "off", and the goal filter (the gate itself, or a measuring one with
// tau 0 that withholds nothing, wherever there are messages and a habit to compare with).
agents::EvalOptions EvalOptionsFor(const Experiment& e, const scenarios::ScenarioPtr& scenario, uint64_t seed);

// Whether evaluation on `scenario` measures communication (comm_rate, message_kl) and utterances
// against the speakers' labels (utterance_entropy, mi_<label>).
bool MeasuresComm(const Experiment& e, const scenarios::ScenarioPtr& scenario);
bool AnalysesUtterances(const Experiment& e, const scenarios::ScenarioPtr& scenario);

}  // namespace infobot::runner
