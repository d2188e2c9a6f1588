// agents/explore/bonus_specs.h — the exploration bonuses' parameter tables (the torch-free half of
// agents/explore/: the experiment loader validates "agent.bonus" without a torch header). A bonus is
// its own files (count.cpp, icm.cpp, ...), one entry here and one line in make_bonus.cpp.
//
//   "bonus": {"type": "icm", "beta": 0.01, "feature_dim": 288, ...}
//
// "type" picks the table; every other key is that table's (unknown keys are refused with the
// closest name); `infobot list` prints every table.
#pragma once

#include <string>
#include <vector>

#include "scenarios/params.h"

namespace infobot::agents {

struct BonusSpec {
  std::string name;  // the "type" value: "count"
  std::string doc;   // one line
  scenarios::ParamTable params;
  // The named statistics it reports per update (metrics.csv columns, beside "bonus" and
  // "bonus_share" that every bonus has).
  std::vector<std::string> stats;
};

// Every bonus, in the order `infobot list` prints them.
const std::vector<BonusSpec>& BonusSpecs();
const BonusSpec* FindBonusSpec(const std::string& name);  // nullptr for "none" or an unknown name
std::vector<std::string> BonusTypes();                     // "none" then every spec's name

}  // namespace infobot::agents
