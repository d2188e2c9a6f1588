// scenarios/runner/random_run.h — the "random" algorithm: uniform random actions over the declared
// spaces, for every seed of an experiment, reporting episode statistics. It is the honest baseline
// of every scenario (and the main job until the trainers exist).
#pragma once

#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "scenarios/runner/experiment.h"

namespace infobot::runner {

struct EpisodeStats {
  uint64_t seed = 0;
  int64_t env_steps = 0;
  int64_t episodes = 0;
  double mean_return = 0, std_return = 0, mean_length = 0;
  std::map<std::string, double> metric_means;  // per-episode metrics, averaged over episodes
  double seconds = 0;
};

// Runs the random policy on one seed for the experiment's budget.
EpisodeStats RunRandom(const Experiment& e, uint64_t seed);

// Prints one line per seed and a mean over seeds.
void PrintStats(const Experiment& e, const std::vector<EpisodeStats>& stats, std::ostream& out);

}  // namespace infobot::runner
