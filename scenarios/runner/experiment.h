// scenarios/runner/experiment.h — the JSON experiment file: what to run, how long, on which seeds.
//
//   {
//     "name": "tmaze_random",                  required; letters, digits, '_', '-', '.' (a folder name)
//     "description": "...",                    optional
//     "scenario": {"name": "gridworld/tmaze",  required; a registered scenario (`infobot list`)
//                  "params": {...}},           optional; checked against the scenario's table
//     "agent": {"algorithm": "random"},        optional; "random" (uniform actions) for now
//     "budget": {"env_steps": 20000,           total environment steps per run (>= num_envs)
//                "num_envs": 16},              instances stepped together
//     "seeds": [0, 1, 2]                       a list of distinct seeds, or a count N (seeds 0..N-1)
//   }
//
// LoadExperiment validates the whole file (building the scenario, so cross-parameter rules are
// checked too) and returns it fully resolved: every default filled in, which is itself a valid
// experiment file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scenarios/json_reader.h"
#include "scenarios/scenario.h"

namespace infobot::runner {

struct Experiment {
  std::string name;
  std::string description;
  scenarios::ScenarioPtr scenario;
  std::string algorithm = "random";
  int64_t env_steps = 20000;
  int num_envs = 16;
  std::vector<uint64_t> seeds{0};
  Json resolved;  // the fully resolved file
};

Experiment LoadExperiment(const Json& doc);
Experiment LoadExperimentFile(const std::string& file);
Experiment LoadExperimentText(const std::string& text, const std::string& source);

}  // namespace infobot::runner
