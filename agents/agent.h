// agents/agent.h — what the run loop (runner/train_run.cpp) needs of any algorithm: the trainer
// interface that on-policy learners (trainer.h: A2C, PPO, REINFORCE), off-policy ones and the
// random agent all implement. Update() collects experience and learns once when the algorithm is
// ready; the checkpoint holds everything that determines the next update; Evaluate plays fresh
// episodes. Algorithms are made by name through the registry (trainer_registry.h).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "agents/env_tensors.h"
#include "agents/evaluate.h"

namespace infobot::agents {

class ValueBufferGoal;  // goal_provider.h

// What one update reports (every value a plain number, for the metrics files).
struct UpdateStats {
  int64_t update = 0;
  int64_t env_steps = 0;
  double policy_loss = 0, value_loss = 0, entropy = 0, kl = 0, bonus = 0;
  // Named statistics of the goal filter (comm_rate, message_kl) and of the communication losses
  // (utterance_info: the positive-signalling estimate of I(utterance; state), nats; goal_prediction
  // and goal_accuracy: the auxiliary head's cross-entropy and accuracy).
  std::vector<std::pair<std::string, double>> filter_stats;
  int64_t episodes = 0;                                          // finished so far
  double seconds_env = 0, seconds_forward = 0, seconds_backward = 0;  // this update's split
};

// The means over an episode window (Agent::episodes()): computed where they are reported (the run
// loop's log points), not at every update.
struct WindowMeans {
  bool empty = true;  // no episode finished yet
  double ret = 0, length = 0;
  std::vector<std::pair<std::string, double>> metrics;  // the scenario's episode metrics, e.g. success
};
WindowMeans Means(const std::deque<EpisodeRecord>& window, const std::vector<std::string>& metric_names);

class Agent {
 public:
  virtual ~Agent() = default;
  virtual std::string algorithm() const = 0;
  // Acts on the batch, observes the steps, updates when ready; one call is one "update" of the
  // metrics files (the random agent: one step of every instance).
  virtual UpdateStats Update() = 0;
  virtual int64_t env_steps() const = 0;
  virtual int64_t updates() const = 0;
  // The last finished episodes (the algorithm's episode window, oldest first).
  virtual const std::deque<EpisodeRecord>& episodes() const = 0;
  // Atomic (temporary file + rename); a loaded checkpoint continues with the exact same next
  // update. A corrupt file, or one of another algorithm, network or scenario, is a RuntimeError.
  virtual void SaveCheckpoint(const std::string& path) const = 0;
  virtual void LoadCheckpoint(const std::string& path) = 0;
  // Fresh episodes of `scenario` (evaluate.h); the agent's training state does not change.
  virtual EvalResult Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const = 0;
  // agent.goal's value-buffer goal, before the first update (MakeAgent sets it); the default
  // refuses (ConfigError at /agent/goal naming the algorithm).
  virtual void SetGoalProvider(std::shared_ptr<ValueBufferGoal> provider);
  // The run's budget in env steps, which the schedules (beta_warmup) are fractions of; the run
  // loop sets it before the first update. The default ignores it (nothing scheduled).
  virtual void SetBudget(int64_t env_steps) { (void)env_steps; }
};

}  // namespace infobot::agents
