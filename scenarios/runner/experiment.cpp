// scenarios/runner/experiment.cpp — see experiment.h.
#include "scenarios/runner/experiment.h"

#include <algorithm>

namespace infobot::runner {

namespace {

void CheckName(const std::string& name, const std::string& path) {
  if (name.empty()) throw ConfigError(path, "must not be empty");
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '-' || c == '.';
    if (!ok)
      throw ConfigError(path, "\"" + name + "\" is used as a folder name: use only letters, digits, '_', '-' and '.'");
  }
  if (name == "." || name == "..") throw ConfigError(path, "\"" + name + "\" is not a usable folder name");
}

std::vector<uint64_t> ReadSeeds(const Json& v, const std::string& path) {
  std::vector<uint64_t> seeds;
  if (v.is_array()) {
    if (v.empty()) throw ConfigError(path, "expected at least one seed, got an empty array");
    for (size_t i = 0; i < v.size(); ++i) {
      const auto s = static_cast<uint64_t>(ReadInt(v[i], JoinPath(path, i), 0, (int64_t{1} << 53)));
      if (std::find(seeds.begin(), seeds.end(), s) != seeds.end())
        throw ConfigError(JoinPath(path, i), "seed " + std::to_string(s) + " is listed twice");
      seeds.push_back(s);
    }
    return seeds;
  }
  if (v.is_number()) {
    const int64_t n = ReadInt(v, path, 1, 1000);
    for (int64_t s = 0; s < n; ++s) seeds.push_back(static_cast<uint64_t>(s));
    return seeds;
  }
  throw ConfigError(path, "expected a list of seeds ([0, 1, 2]) or a seed count (3), got " + DescribeValue(v));
}

}  // namespace

Experiment LoadExperiment(const Json& doc) {
  Experiment e;
  ObjectReader top(doc, "");
  e.name = top.RequiredString("name");
  CheckName(e.name, "/name");
  e.description = top.String("description", "");

  const Json& scenario = top.Required("scenario");
  e.scenario = scenarios::MakeScenario(scenario, "/scenario");

  if (const Json* agent = top.Optional("agent")) {
    ObjectReader a(*agent, "/agent");
    e.algorithm = a.Choice("algorithm", e.algorithm, {"random"});
    a.Finish();
  }
  if (const Json* budget = top.Optional("budget")) {
    ObjectReader b(*budget, "/budget");
    e.num_envs = static_cast<int>(b.Int("num_envs", e.num_envs, 1, 4096));
    e.env_steps = b.Int("env_steps", e.env_steps, 1, int64_t{1} << 40);
    if (e.env_steps < e.num_envs)
      throw ConfigError("/budget/env_steps", "must be at least num_envs (" + std::to_string(e.num_envs) +
                                                 ") so every instance takes a step, got " + std::to_string(e.env_steps));
    b.Finish();
  }
  if (const Json* seeds = top.Optional("seeds")) e.seeds = ReadSeeds(*seeds, "/seeds");
  top.Finish();

  e.resolved = Json::object();
  e.resolved["name"] = e.name;
  if (!e.description.empty()) e.resolved["description"] = e.description;
  e.resolved["scenario"] = {{"name", e.scenario->info().name}, {"params", e.scenario->params().ToJson()}};
  e.resolved["agent"] = {{"algorithm", e.algorithm}};
  e.resolved["budget"] = {{"env_steps", e.env_steps}, {"num_envs", e.num_envs}};
  e.resolved["seeds"] = e.seeds;
  return e;
}

Experiment LoadExperimentText(const std::string& text, const std::string& source) {
  return LoadExperiment(ParseJson(text, source));
}

Experiment LoadExperimentFile(const std::string& file) {
  const Json doc = LoadJsonFile(file);
  try {
    return LoadExperiment(doc);
  } catch (const ConfigError& e) {
    // Prefix the file so the one-line message says where to look.
    throw ConfigError(file + ":" + (e.path().empty() ? std::string("(document root)") : e.path()), e.detail());
  }
}

}  // namespace infobot::runner
