// runner/experiment.h — the JSON experiment file: what to run, how long, on which seeds,
// in which variants, evaluated how, compared with which published figures.
//
//   {
//     "name": "tmaze_compare",                 required; letters, digits, '_', '-', '.' (a folder name)
//     "description": "...",                    optional
//     "scenario": {"name": "gridworld/tmaze",  required; a registered scenario (`infobot list`)
//                  "params": {...}},           optional; checked against the scenario's table
//     "agent": {"algorithm": "a2c",            "a2c" (default) | "ppo" | "reinforce" | "random"
//               "network": {...},              agents/options.h (body, bottleneck, z_dim, ...)
//               "options": {...},              the algorithm's options (lr, beta, n_steps, ...)
//               "bonus": {...}},               exploration bonus (none | count | infobot)
//     "budget": {"env_steps": 200000,          total environment steps per run (>= num_envs)
//                "num_envs": 16},              instances stepped together
//     "evaluation": {"every": 20000,           env steps between evaluations (0: at the end only)
//                    "episodes": 100,          per evaluation scenario
//                    "greedy": false,          true: mode actions and the bottleneck's mean;
//                                              false: sampled, as in training (the default)
//                    "scenarios": {"test": {"params": {"split": "test"}}}},
//                                              extra scenarios: same scenario with these params
//                                              merged on, or {"name": ..., "params": ...}; the
//                                              training scenario is always evaluated as "train"
//     "log": {"every": 4000},                  env steps between metrics rows (default budget / 50)
//     "checkpoint": {"every": 40000},          env steps between checkpoints (default budget / 5)
//     "seeds": [0, 1, 2],                      a list of distinct seeds, or a count N (0..N-1)
//     "output": "runs",                        where runs/<name>/<variant>/seed-<k>/ go
//     "reference": [{"metric": "eval/test/success", "value": 0.81, "source": "InfoBot Table 2"}],
//     "sweep": {"agent.options.lr": [7e-4, 3e-4]},   optional; each point its own variant (below)
//     "compare": [["infobot", "baseline"]],    optional; pairs the report tests (Welch's t)
//     "efficiency": {"metric": "success", "reference": "infobot", "fraction": 0.9},
//                                              optional; the report's sample-efficiency table
//     "headline": ["eval/train/success"],      optional; metrics report.md shows first, in this order
//     "variants": {"infobot": {}, "baseline": {"agent": {"network": {"bottleneck": "none"}}}}
//   }
//
// Variants are JSON merge patches (RFC 7386: objects merge, null deletes, anything else replaces)
// applied to the file without its "variants" key; a variant may carry its own "reference". Without
// variants the file is one variant, "default". LoadPlan validates every variant completely (the
// scenario is built, so cross-parameter rules are checked too) before anything runs; an error in
// a variant's own keys is reported at its path in the file (/variants/<name>/...). Each run's
// resolved config (every default filled in, "variant" and one seed) is itself a valid input.
//
// "sweep" maps paths (the --set syntax: "a.b.c" or "/a/b/c") to non-empty lists of numbers,
// booleans or plain strings. It is read from each variant after its patch (so a variant may add
// keys, or drop the sweep with "sweep": null) and crossed: every combination is its own variant,
// named <variant>.<last key>-<value> per key, the keys' paths sorted ("icm.beta-0.01.lr-0.0003",
// numbers in their shortest exact form). A point's resolved config has no "sweep"; it records
// "sweep_point": {"base": <variant>, "values": {<key>: <value>}} instead (runner/sweep.h).
// "compare" lists pairs of variant names, or of swept variants' names (the base: the point with
// the best mean, per metric); LoadPlan checks the names against the file's variants when it has
// more than one (a run's config.json names the others). The plan's variants are in name order.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "agents/options.h"
#include "core/json_reader.h"
#include "scenarios/scenario.h"

namespace infobot::runner {

struct EvalScenario {
  std::string label;  // "train", "test", ...
  scenarios::ScenarioPtr scenario;
};

struct Reference {
  std::string metric;
  double value = 0;
  std::string source;
};

// "efficiency": the report measures, for every run, the env steps until `metric` (a metrics.csv
// column) first reaches `fraction` of the way from the reference variant's mean first logged
// value to its mean last one (runner/report.h).
struct Efficiency {
  std::string metric, reference;  // metric empty: not declared
  double fraction = 0.9;
};

// One variant of an experiment (every seed of it).
struct Experiment {
  std::string name;
  std::string description;
  std::string variant = "default";
  scenarios::ScenarioPtr scenario;
  agents::AgentConfig agent;
  int64_t env_steps = 200000;
  int num_envs = 16;
  int64_t eval_every = 0;  // 0: only at the end
  int eval_episodes = 100;
  bool eval_greedy = false;
  std::vector<EvalScenario> eval_scenarios;  // "train" first
  int64_t log_every = 0;
  int64_t checkpoint_every = 0;
  std::vector<uint64_t> seeds{0};
  std::string output = "runs";
  std::vector<Reference> references;
  std::vector<std::pair<std::string, std::string>> compare;  // variant (or sweep base) names
  Efficiency efficiency;
  std::vector<std::string> headline;  // metrics the report's table shows first
  std::string sweep_base;  // a sweep point: the variant it was expanded from; "" otherwise
  Json sweep_values;       // a sweep point: {"<key as written>": value, ...}
  Json resolved;           // the fully resolved variant (all seeds)

  bool evaluates() const { return eval_episodes > 0; }
  // The resolved config of one run of this variant: `resolved` with "seeds": [seed].
  Json RunConfig(uint64_t seed) const;
};

// One variant of one seed list; refuses "variants" and "sweep" (LoadPlan expands those).
Experiment LoadExperiment(const Json& doc);
Experiment LoadExperimentFile(const std::string& file);
Experiment LoadExperimentText(const std::string& text, const std::string& source);

// Command-line changes to a file, applied in this order: --set overrides on the document, then the
// variant filter, then the seed count.
struct PlanOptions {
  std::vector<std::string> set;       // "path=value": path "a.b.c" or "/a/b/c"; value JSON, else a string
  std::vector<std::string> variants;  // empty: all; a swept variant's name selects all its points
  int64_t seeds = 0;                  // > 0: seeds 0..N-1
};

struct Plan {
  std::string name;
  std::vector<Experiment> variants;
};

Plan LoadPlan(const Json& doc, const PlanOptions& options = {});
Plan LoadPlanFile(const std::string& file, const PlanOptions& options = {});
// The plan as an experiment file that loads back to the same resolved variants: one variant's
// resolved config; with several, the first variant's as the base and each variant a JSON merge
// patch (RFC 7386) from it ("infobot validate" prints this). Sweeps come out expanded, one
// variant per point. A plan cut by PlanOptions::variants keeps "compare" pairs naming the
// variants left out, which that file then refuses.
Json PlanToJson(const Plan& plan);

// Applies one "path=value" override to `doc` (creating objects on the way). ConfigError at
// "--set <path>" when the path crosses a non-object.
void ApplySet(Json& doc, const std::string& assignment);
// The keys of a --set path ("a.b.c", or the JSON pointer "/a/b/c" with ~1 and ~0 decoded);
// ConfigError at `where` for an empty key or a bad '~' escape.
std::vector<std::string> SplitSetPath(const std::string& path, const std::string& where);
// Sets doc[keys[0]][keys[1]]... = value, creating objects on the way; ConfigError at `where` when
// the path crosses a non-object.
void SetAtKeys(Json& doc, const std::vector<std::string>& keys, const Json& value, const std::string& where);

// Refuses a name that cannot be a folder name (variants, experiments, labels) at `path`.
void CheckName(const std::string& name, const std::string& path);

}  // namespace infobot::runner
