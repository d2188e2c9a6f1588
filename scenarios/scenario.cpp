// scenarios/scenario.cpp — see scenario.h.
#include "scenarios/scenario.h"

#include <algorithm>
#include <cmath>

namespace infobot::scenarios {

double CellMap::Max() const {
  double m = NAN;
  for (double v : value)
    if (!std::isnan(v) && (std::isnan(m) || v > m)) m = v;
  return m;
}

int ScenarioInfo::obs_offset(int a) const {
  int off = 0;
  for (int i = 0; i < a; ++i) off += agents[i].observation.size();
  return off;
}
int ScenarioInfo::goal_offset(int a) const {
  int off = 0;
  for (int i = 0; i < a; ++i) off += agents[i].goal.size();
  return off;
}
int ScenarioInfo::discrete_offset(int a) const {
  int off = 0;
  for (int i = 0; i < a; ++i) off += agents[i].discrete_actions.size();
  return off;
}
int ScenarioInfo::continuous_offset(int a) const {
  int off = 0;
  for (int i = 0; i < a; ++i) off += agents[i].continuous_actions.size();
  return off;
}

void StateReader::Need(size_t n) const {
  if (pos_ + n > size_)
    throw RuntimeError("environment state is shorter than this scenario's (a checkpoint of another scenario?)");
}

void StateReader::Refuse(const std::string& field, const std::string& what) {
  throw RuntimeError("environment state: " + field + " is " + what +
                     " (a damaged checkpoint, or one of another scenario or version)");
}

Registry& Registry::Get() {
  static Registry* registry = new Registry();  // never destroyed: safe during static destruction
  return *registry;
}

bool Registry::Add(ScenarioEntry entry) {
  INFOBOT_CHECK(Find(entry.name) == nullptr);  // two scenarios registered under one name
  entries_.push_back(std::move(entry));
  return true;
}

const ScenarioEntry* Registry::Find(const std::string& name) const {
  for (const auto& e : entries_)
    if (e.name == name) return &e;
  return nullptr;
}

std::vector<std::string> Registry::Names() const {
  std::vector<std::string> names;
  for (const auto& e : entries_) names.push_back(e.name);
  std::sort(names.begin(), names.end());
  return names;
}

ScenarioPtr MakeScenario(const std::string& name, const Json& params, const std::string& path) {
  const ScenarioEntry* entry = Registry::Get().Find(name);
  if (!entry) {
    const auto names = Registry::Get().Names();
    std::string msg = "unknown scenario \"" + name + "\"";
    const std::string near = ClosestMatch(name, names);
    if (!near.empty()) msg += "; did you mean \"" + near + "\"?";
    msg += " (registered: " + JoinQuoted(names, ", ") + "; `infobot list` shows them)";
    throw ConfigError(JoinPath(path, "name"), msg);
  }
  const std::string params_path = JoinPath(path, "params");
  return entry->make(entry->params.Resolve(params, params_path), params_path);
}

ScenarioPtr MakeScenario(const Json& spec, const std::string& path) {
  ObjectReader r(spec, path);
  const std::string name = r.RequiredString("name");
  const Json* params = r.Optional("params");
  r.Finish();
  return MakeScenario(name, params ? *params : Json(), path);
}

}  // namespace infobot::scenarios
