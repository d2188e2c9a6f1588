// runner/catalogue.cpp — see catalogue.h.
#include "runner/catalogue.h"

#include <sstream>

#include "agents/algorithm.h"
#include "agents/explore/bonus_specs.h"
#include "scenarios/scenario.h"

namespace infobot::runner {

namespace {

// A table cell: pipes escaped (GitHub tables split on them, even inside code spans).
std::string Cell(const std::string& text) {
  std::string out;
  for (char c : text) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

std::string MarkdownTable(const scenarios::ParamTable& table) {
  if (table.defs().empty()) return "No parameters.\n";
  std::ostringstream s;
  s << "| name | type | default | range | doc |\n|---|---|---|---|---|\n";
  for (const auto& d : table.defs())
    s << "| `" << d.name << "` | " << d.TypeName() << " | `" << Cell(d.default_value.dump()) << "` | " << Cell(d.RangeText())
      << " | " << Cell(d.doc) << " |\n";
  return s.str();
}

}  // namespace

std::string CatalogueText(bool names_only) {
  const auto& scenarios = scenarios::Registry::Get();
  std::ostringstream s;
  if (names_only) {
    for (const auto& name : scenarios.Names()) s << name << "\n";
    return s.str();
  }
  s << "Scenarios (\"scenario\": {\"name\": ..., \"params\": {...}}):\n\n";
  for (const auto& name : scenarios.Names()) {
    const auto* e = scenarios.Find(name);
    s << name << " — " << e->doc << "\n" << e->params.Format("    ") << "\n";
  }
  const auto& algorithms = agents::AlgorithmRegistry::Get();
  s << "Algorithms (\"agent\": {\"algorithm\": ..., \"options\": {...}}):\n\n";
  for (const auto& name : algorithms.Names()) {
    const auto* a = algorithms.Find(name);
    s << name << " — " << a->doc << "\n";
    if (a->options.defs().empty())
      s << "    (no options)\n\n";
    else
      s << a->options.Format("    ") << "\n";
  }
  s << "Exploration bonuses (\"agent\": {\"bonus\": {\"type\": ..., ...}}; a2c, ppo, reinforce):\n\n";
  for (const auto& b : agents::BonusSpecs()) s << b.name << " — " << b.doc << "\n" << b.params.Format("    ") << "\n";
  return s.str();
}

std::string CatalogueMarkdown() {
  std::ostringstream s;
  s << "# Scenarios and algorithms\n\n"
    << "Every registered scenario and algorithm with its parameter table. This page is generated from the\n"
    << "tables in the code (`infobot list --markdown > docs/scenarios.md`); the test `cli:docs` fails when\n"
    << "it is stale. What the scenarios model and how faithfully: [grids.md](grids.md),\n"
    << "[particles.md](particles.md); the algorithms: [algorithms.md](algorithms.md).\n\n"
    << "## Scenarios\n\n"
    << "An experiment names one as `\"scenario\": {\"name\": ..., \"params\": {...}}`; unknown parameters are\n"
    << "refused with the closest name.\n\n";
  const auto& scenarios = scenarios::Registry::Get();
  for (const auto& name : scenarios.Names()) {
    const auto* e = scenarios.Find(name);
    s << "### `" << name << "`\n\n" << e->doc << "\n\n" << MarkdownTable(e->params) << "\n";
  }
  s << "## Algorithms\n\n"
    << "An experiment names one as `\"agent\": {\"algorithm\": ..., \"options\": {...}}`; the options are the\n"
    << "algorithm's own table, with its defaults.\n\n";
  const auto& algorithms = agents::AlgorithmRegistry::Get();
  for (const auto& name : algorithms.Names()) {
    const auto* a = algorithms.Find(name);
    s << "### `" << name << "`\n\n" << a->doc << ".";
    if (!a->learns) s << " Takes no network, options, bonus or communication settings.";
    if (a->comm_aids) s << " Supports the listener gate, goal prediction, the differentiable channel and signalling.";
    if (a->central_critic) s << " Supports the central critic.";
    s << "\n\n" << MarkdownTable(a->options) << "\n";
  }
  s << "## Exploration bonuses\n\n"
    << "An experiment adds one as `\"agent\": {\"bonus\": {\"type\": ..., ...}}` (a2c, ppo and reinforce): the\n"
    << "other keys are the type's table. Each bonus also reports `bonus` (its mean per step) and `bonus_share`\n"
    << "(its share of the absolute reward) per update, beside its own statistics; see\n"
    << "[algorithms.md](algorithms.md#exploration-bonuses).\n\n";
  for (const auto& b : agents::BonusSpecs()) {
    s << "### `" << b.name << "`\n\n" << b.doc << ". Statistics: ";
    for (size_t i = 0; i < b.stats.size(); ++i) s << (i ? ", " : "") << "`" << b.stats[i] << "`";
    s << ".\n\n" << MarkdownTable(b.params) << "\n";
  }
  std::string out = s.str();
  out.pop_back();  // one newline at the end of the file
  return out;
}

}  // namespace infobot::runner
