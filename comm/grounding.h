// comm/grounding.h — what the agents' utterances mean: utterances counted against the speakers'
// labels (ScenarioInfo::label_names, e.g. a Mordatch speaker's goal type, colour and shape) at every
// evaluation step (agents::EvalOptions::on_actions), the utterance an agent chose in a state with
// that state's labels. Silence is counted apart and enters no statistic.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/vector_env.h"

namespace infobot::comm {

struct UtteranceCounts {
  // Empty counts for `info`: empty() when no agent speaks or the scenario declares no labels.
  static UtteranceCounts For(const scenarios::ScenarioInfo& info);
  // Counts one step: `discrete` [rows x components] the actions chosen, `env`'s labels the states'.
  void Count(const scenarios::VectorEnv& env, const int64_t* discrete, int64_t components);

  std::vector<std::string> label_names;
  std::vector<std::vector<std::string>> label_values;
  int vocab = 0;                            // symbols, silence excluded
  int64_t silent = 0, spoken = 0;
  std::vector<int64_t> symbol;              // [vocab]
  std::vector<std::vector<int64_t>> joint;  // [label][value * vocab + symbol], label value >= 0 only

  bool empty() const { return vocab == 0; }
  double Entropy() const;                     // H(U) over spoken utterances, nats
  double MutualInformation(size_t label) const;  // plug-in I(U; label) from the joint counts, nats
  // For each symbol used: how often, and the value of each label it co-occurs with most, with
  // P(value | symbol). Markdown.
  std::string GroundingTable() const;
};

}  // namespace infobot::comm
