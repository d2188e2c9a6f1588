// runner/experiment.cpp — see experiment.h.
#include "runner/experiment.h"

#include <algorithm>
#include <cmath>

#include "agents/algorithm.h"

namespace infobot::runner {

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

namespace {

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

Reference ReadReference(const Json& v, const std::string& path) {
  ObjectReader r(v, path);
  Reference ref;
  ref.metric = r.RequiredString("metric");
  const Json& value = r.Required("value");
  if (!value.is_number()) throw ConfigError(r.PathOf("value"), "expected a number, got " + DescribeValue(value));
  ref.value = value.get<double>();
  ref.source = r.RequiredString("source");
  r.Finish();
  return ref;
}

// "compare": pairs of two distinct variant names, each pair once. Whether the names are the
// experiment's variants is LoadPlan's check: a run's config holds only its own variant.
std::vector<std::pair<std::string, std::string>> ReadCompare(const Json& v, const std::string& path) {
  if (!v.is_array())
    throw ConfigError(path, "expected a list of variant pairs ([[\"infobot\", \"baseline\"]]), got " + DescribeValue(v));
  std::vector<std::pair<std::string, std::string>> pairs;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string at = JoinPath(path, i);
    const Json& p = v[i];
    if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
      throw ConfigError(at, "expected a pair of variant names ([\"infobot\", \"baseline\"]), got " + DescribeValue(p));
    const std::string a = p[0].get<std::string>(), b = p[1].get<std::string>();
    CheckName(a, JoinPath(at, size_t{0}));
    CheckName(b, JoinPath(at, size_t{1}));
    if (a == b) throw ConfigError(at, "compares \"" + a + "\" with itself; name two different variants");
    for (size_t j = 0; j < pairs.size(); ++j)
      if ((pairs[j].first == a && pairs[j].second == b) || (pairs[j].first == b && pairs[j].second == a))
        throw ConfigError(at, "compares the same two variants as " + JoinPath(path, j));
    pairs.emplace_back(a, b);
  }
  return pairs;
}

// "efficiency": {"metric": ..., "reference": <variant>, "fraction": (0, 1]}. Whether the reference
// is a variant of the experiment is LoadPlan's check, as for "compare".
Efficiency ReadEfficiency(const Json& v, const std::string& path) {
  ObjectReader r(v, path);
  Efficiency e;
  e.metric = r.RequiredString("metric");
  if (e.metric.empty()) throw ConfigError(JoinPath(path, "metric"), "must name a metrics.csv column, e.g. \"success\"");
  e.reference = r.RequiredString("reference");
  CheckName(e.reference, JoinPath(path, "reference"));
  e.fraction = r.Float("fraction", e.fraction, 1e-6, 1.0);
  r.Finish();
  return e;
}

// "headline": distinct non-empty metric names (any the runs report; others are ignored).
std::vector<std::string> ReadHeadline(const Json& v, const std::string& path) {
  if (!v.is_array())
    throw ConfigError(path, "expected a list of metric names ([\"eval/train/success\"]), got " + DescribeValue(v));
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size(); ++i) {
    const std::string at = JoinPath(path, i);
    if (!v[i].is_string() || v[i].get<std::string>().empty())
      throw ConfigError(at, "expected a metric name (a metrics.csv column), got " + DescribeValue(v[i]));
    const std::string m = v[i].get<std::string>();
    if (std::find(out.begin(), out.end(), m) != out.end()) throw ConfigError(at, "\"" + m + "\" is listed twice");
    out.push_back(m);
  }
  return out;
}

// "sweep_point": what LoadPlan records in each point of a sweep (its base variant and values).
void ReadSweepPoint(const Json& v, Experiment* e) {
  ObjectReader r(v, "/sweep_point");
  e->sweep_base = r.RequiredString("base");
  CheckName(e->sweep_base, r.PathOf("base"));
  const Json& values = r.Required("values");
  if (!values.is_object() || values.empty())
    throw ConfigError(r.PathOf("values"), "expected the point's values by sweep key ({\"agent.options.lr\": 0.001}), got " +
                                              DescribeValue(values));
  e->sweep_values = values;
  r.Finish();
}

// The scenario of one evaluation entry: {"params": {...}} merged onto the training scenario's
// parameters, or {"name": ..., "params": ...} for another scenario (its defaults + params).
scenarios::ScenarioPtr ReadEvalScenario(const Json& v, const std::string& path, const scenarios::ScenarioPtr& train) {
  if (!v.is_object()) throw ConfigError(path, "expected a JSON object ({\"params\": {...}} or {\"name\": ..., \"params\": ...}), got " + DescribeValue(v));
  Json spec = v;
  if (!spec.contains("name") || spec["name"] == train->info().name) {
    Json params = train->params().ToJson();
    if (spec.contains("params")) {
      if (!spec["params"].is_object())
        throw ConfigError(JoinPath(path, "params"), "expected a JSON object, got " + DescribeValue(spec["params"]));
      params.merge_patch(spec["params"]);
    }
    spec["name"] = train->info().name;
    spec["params"] = params;
  }
  return scenarios::MakeScenario(spec, path);
}

}  // namespace

Json Experiment::RunConfig(uint64_t seed) const {
  Json j = resolved;
  j["seeds"] = Json::array({seed});
  return j;
}

namespace {

// "budget": env steps and instances.
void ReadBudget(ObjectReader& top, Experiment* e) {
  const Json* budget = top.Optional("budget");
  if (!budget) return;
  ObjectReader b(*budget, "/budget");
  e->num_envs = static_cast<int>(b.Int("num_envs", e->num_envs, 1, 4096));
  e->env_steps = b.Int("env_steps", e->env_steps, 1, int64_t{1} << 40);
  if (e->env_steps < e->num_envs)
    throw ConfigError("/budget/env_steps", "must be at least num_envs (" + std::to_string(e->num_envs) +
                                               ") so every instance takes a step, got " + std::to_string(e->env_steps));
  b.Finish();
}

// "evaluation": its schedule and the evaluation scenarios (the training one first, as "train").
void ReadEvaluation(ObjectReader& top, Experiment* e) {
  Json eval_specs = Json::object();
  if (const Json* ev = top.Optional("evaluation")) {
    ObjectReader r(*ev, "/evaluation");
    e->eval_every = r.Int("every", e->eval_every, 0, int64_t{1} << 40);
    e->eval_episodes = static_cast<int>(r.Int("episodes", e->eval_episodes, 0, 1000000));
    e->eval_greedy = r.Bool("greedy", e->eval_greedy);
    if (const Json* sc = r.Optional("scenarios")) {
      if (!sc->is_object())
        throw ConfigError(r.PathOf("scenarios"), "expected an object of named scenarios ({\"test\": {\"params\": {...}}}), got " +
                                                     DescribeValue(*sc));
      eval_specs = *sc;
    }
    r.Finish();
  }
  if (e->evaluates()) e->eval_scenarios.push_back({"train", e->scenario});
  for (auto it = eval_specs.begin(); it != eval_specs.end(); ++it) {
    const std::string path = JoinPath("/evaluation/scenarios", it.key());
    CheckName(it.key(), path);
    if (it.key() == "train") throw ConfigError(path, "\"train\" is the training scenario, evaluated always; choose another name");
    if (!e->evaluates()) throw ConfigError(path, "evaluation scenarios need \"episodes\" > 0");
    e->eval_scenarios.push_back({it.key(), ReadEvalScenario(it.value(), path, e->scenario)});
  }
}

// "log" and "checkpoint": env steps between metrics rows and between checkpoints.
void ReadSchedules(ObjectReader& top, Experiment* e) {
  e->log_every = std::max<int64_t>(1, e->env_steps / 50);
  e->checkpoint_every = std::max<int64_t>(1, e->env_steps / 5);
  if (const Json* log = top.Optional("log")) {
    ObjectReader r(*log, "/log");
    e->log_every = r.Int("every", e->log_every, 1, int64_t{1} << 40);
    r.Finish();
  }
  if (const Json* ck = top.Optional("checkpoint")) {
    ObjectReader r(*ck, "/checkpoint");
    e->checkpoint_every = r.Int("every", e->checkpoint_every, 1, int64_t{1} << 40);
    r.Finish();
  }
}

// The fully resolved config: every default filled in, itself a valid input.
Json Resolved(const Experiment& e) {
  Json j = Json::object();
  j["name"] = e.name;
  if (!e.description.empty()) j["description"] = e.description;
  j["variant"] = e.variant;
  j["scenario"] = {{"name", e.scenario->info().name}, {"params", e.scenario->params().ToJson()}};
  j["agent"] = e.agent.ToJson();
  j["budget"] = {{"env_steps", e.env_steps}, {"num_envs", e.num_envs}};
  Json scen = Json::object();
  for (const auto& es : e.eval_scenarios)
    if (es.label != "train")
      scen[es.label] = {{"name", es.scenario->info().name}, {"params", es.scenario->params().ToJson()}};
  j["evaluation"] = {{"every", e.eval_every}, {"episodes", e.eval_episodes}, {"greedy", e.eval_greedy}, {"scenarios", scen}};
  j["log"] = {{"every", e.log_every}};
  j["checkpoint"] = {{"every", e.checkpoint_every}};
  j["seeds"] = e.seeds;
  j["output"] = e.output;
  Json refs = Json::array();
  for (const auto& r : e.references) refs.push_back({{"metric", r.metric}, {"value", r.value}, {"source", r.source}});
  j["reference"] = refs;
  if (!e.compare.empty()) {
    Json pairs = Json::array();
    for (const auto& [a, b] : e.compare) pairs.push_back({a, b});
    j["compare"] = pairs;
  }
  if (!e.headline.empty()) j["headline"] = e.headline;
  if (!e.efficiency.metric.empty())
    j["efficiency"] = {{"metric", e.efficiency.metric}, {"reference", e.efficiency.reference}, {"fraction", e.efficiency.fraction}};
  if (!e.sweep_base.empty()) j["sweep_point"] = {{"base", e.sweep_base}, {"values", e.sweep_values}};
  return j;
}

// What the agent block asks of the scenario: sac's action space, agent.goal's empty goal channel.
void CheckAgentFitsScenario(const Experiment& e) {
  const auto& info = e.scenario->info();
  const auto& a = info.agents[0];
  const auto* spec = agents::AlgorithmRegistry::Get().Find(e.agent.algorithm);
  const auto& box = a.continuous_actions;
  if (spec->continuous_only &&
      (a.discrete_actions.size() > 0 || box.size() == 0 || !std::isfinite(box.low()) || !std::isfinite(box.high())))
    throw ConfigError("/agent/algorithm", e.agent.algorithm + " needs a continuous action space with finite bounds and no "
                                          "discrete part; " + info.name + "'s actions are " +
                                          a.discrete_actions.ToString() + " + " + box.ToString() +
                                          " (use a2c or ppo, or a control/ scenario)");
  if (e.agent.goal.enabled() && a.goal.size() > 0)
    throw ConfigError("/agent/goal/type", info.name + " has its own goal channel (" + std::to_string(a.goal.size()) +
                                              " values); the value-buffer goal is for scenarios without one "
                                              "(control/, atari/): use \"none\"");
}

}  // namespace

Experiment LoadExperiment(const Json& doc) {
  Experiment e;
  ObjectReader top(doc, "");
  e.name = top.RequiredString("name");
  CheckName(e.name, "/name");
  e.description = top.String("description", "");
  e.variant = top.String("variant", e.variant);
  CheckName(e.variant, "/variant");
  e.scenario = scenarios::MakeScenario(top.Required("scenario"), "/scenario");
  const Json* agent = top.Optional("agent");  // absent: every default (a2c's table resolved)
  e.agent = agents::AgentConfig::FromJson(agent ? *agent : Json::object(), "/agent");
  if (e.agent.comm.mode == "gate" && e.scenario->info().agents[0].message_blocks == 0)
    throw ConfigError("/agent/comm/mode", "the gate withholds messages received on the goal channel, and " +
                                              e.scenario->info().name +
                                              "'s goal channel holds none (particle scenarios: \"message_channel\": \"goal\")");
  CheckAgentFitsScenario(e);
  ReadBudget(top, &e);
  ReadEvaluation(top, &e);
  ReadSchedules(top, &e);
  if (const Json* seeds = top.Optional("seeds")) e.seeds = ReadSeeds(*seeds, "/seeds");
  e.output = top.String("output", e.output);
  if (e.output.empty()) throw ConfigError("/output", "must not be empty (a folder, e.g. \"runs\")");
  if (const Json* ref = top.Optional("reference")) {
    if (ref->is_array()) {
      for (size_t i = 0; i < ref->size(); ++i) e.references.push_back(ReadReference((*ref)[i], JoinPath("/reference", i)));
    } else {
      e.references.push_back(ReadReference(*ref, "/reference"));
    }
  }
  if (const Json* cmp = top.Optional("compare")) e.compare = ReadCompare(*cmp, "/compare");
  if (const Json* eff = top.Optional("efficiency")) e.efficiency = ReadEfficiency(*eff, "/efficiency");
  if (const Json* head = top.Optional("headline")) e.headline = ReadHeadline(*head, "/headline");
  if (const Json* point = top.Optional("sweep_point")) ReadSweepPoint(*point, &e);
  if (top.Has("variants"))
    throw ConfigError("/variants", "variants are expanded by `infobot run` (LoadPlan); a single run's config has none");
  if (top.Has("sweep"))
    throw ConfigError("/sweep", "sweeps are expanded into variants by `infobot run` (LoadPlan); a single run's config has none");
  top.Finish();
  e.resolved = Resolved(e);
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
