// runner/run_metrics.h — the columns of a run's metrics files, each declared once with its
// producer: the header of metrics.csv and the values of every row come from the same list.
//
//   step, update, wall_seconds, sps         the run loop's own
//   episodes, return, length, <metric>...   the update's episode window (UpdateStats)
//   policy_loss, value_loss, entropy, kl, bonus, and the named statistics the configuration
//                                           produces (comm_rate, message_kl, utterance_info,
//                                           goal_prediction, goal_accuracy): learners only
//   eval/<label>/return, length, kl, comm_rate, message_kl, utterance_entropy, mi_<label>...,
//   <metric>...                             each evaluation scenario's EvalResult
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "agents/agent.h"
#include "comm/grounding.h"
#include "core/json_reader.h"
#include "runner/experiment.h"

namespace infobot::runner {

// One update's outcome: its stats and the episode window's means at that point.
struct UpdateReport {
  agents::UpdateStats stats;
  agents::WindowMeans window;
};

// One evaluation scenario's outcome: the agent's result and the utterances counted during it
// (empty where the scenario has no utterances or no labels).
struct EvalReport {
  agents::EvalResult result;
  comm::UtteranceCounts utterances;
};

class RunMetrics {
 public:
  explicit RunMetrics(const Experiment& e);
  const std::vector<std::string>& columns() const { return columns_; }
  // Writes the update's columns into `row`: its stats and the agent's episode-window means (null
  // where the value does not exist yet, e.g. the return before the first finished episode).
  void FromUpdate(const UpdateReport& update, Json* row) const;
  // Writes evaluation scenario k's columns (Experiment::eval_scenarios order).
  void FromEval(size_t k, const EvalReport& report, Json* row) const;

 private:
  template <class Source>
  using Producers = std::vector<std::pair<std::string, std::function<Json(const Source&)>>>;
  template <class Source>
  void Declare(Producers<Source>* list, std::string name, std::function<Json(const Source&)> get);

  std::vector<std::string> columns_;
  Producers<UpdateReport> update_;
  std::vector<Producers<EvalReport>> eval_;
};

}  // namespace infobot::runner
