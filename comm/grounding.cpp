// comm/grounding.cpp — see grounding.h.
#include "comm/grounding.h"

#include <cmath>
#include <cstdio>

namespace infobot::comm {

UtteranceCounts UtteranceCounts::For(const scenarios::ScenarioInfo& info) {
  UtteranceCounts uc;
  const size_t L = info.label_names.size();
  int speaker_spec = -1;
  for (int a = 0; a < info.num_agents(); ++a)
    if (info.agents[a].utterance_component >= 0) speaker_spec = a;
  if (L == 0 || speaker_spec < 0) return uc;
  const auto& spec = info.agents[speaker_spec];
  uc.label_names = info.label_names;
  uc.label_values = info.label_values;
  uc.vocab = spec.discrete_actions.nvec()[spec.utterance_component] - (spec.silent_symbol >= 0 ? 1 : 0);
  uc.symbol.assign(uc.vocab, 0);
  for (size_t l = 0; l < L; ++l) uc.joint.emplace_back(info.label_values[l].size() * uc.vocab, 0);
  return uc;
}

void UtteranceCounts::Count(const scenarios::VectorEnv& env, const int64_t* ap, int64_t comps) {
  if (empty()) return;
  const auto& info = env.info();
  const int agents = info.num_agents();
  const size_t L = label_names.size();
  const int32_t* labels = env.labels();
  for (int i = 0; i < env.num_envs(); ++i)
    for (int a = 0; a < agents; ++a) {
      const auto& spec = info.agents[a];
      if (spec.utterance_component < 0) continue;
      const int64_t sym = ap[(static_cast<int64_t>(i) * agents + a) * comps + spec.utterance_component];
      if (sym == spec.silent_symbol) {
        ++silent;
        continue;
      }
      ++spoken;
      ++symbol[sym];
      for (size_t l = 0; l < L; ++l) {
        const int32_t v = labels[(static_cast<size_t>(i) * agents + a) * L + l];
        if (v >= 0) ++joint[l][v * vocab + sym];
      }
    }
}

double UtteranceCounts::Entropy() const {
  if (spoken == 0) return 0.0;
  double h = 0;
  for (int64_t c : symbol)
    if (c > 0) {
      const double p = static_cast<double>(c) / spoken;
      h -= p * std::log(p);
    }
  return h;
}

double UtteranceCounts::MutualInformation(size_t label) const {
  const auto& j = joint[label];
  const size_t values = label_values[label].size();
  int64_t n = 0;
  for (int64_t c : j) n += c;
  if (n == 0) return 0.0;
  std::vector<double> pu(vocab, 0.0), pv(values, 0.0);
  for (size_t v = 0; v < values; ++v)
    for (int u = 0; u < vocab; ++u) {
      const double p = static_cast<double>(j[v * vocab + u]) / n;
      pu[u] += p;
      pv[v] += p;
    }
  double mi = 0;
  for (size_t v = 0; v < values; ++v)
    for (int u = 0; u < vocab; ++u) {
      const double p = static_cast<double>(j[v * vocab + u]) / n;
      if (p > 0) mi += p * std::log(p / (pu[u] * pv[v]));
    }
  return mi;
}

std::string UtteranceCounts::GroundingTable() const {
  std::string md = "| symbol | uses |";
  for (const auto& name : label_names) md += " " + name + " (P) |";
  md += "\n|---|---|";
  for (size_t l = 0; l < label_names.size(); ++l) md += "---|";
  md += "\n";
  for (int u = 0; u < vocab; ++u) {
    if (symbol[u] == 0) continue;
    char head[64];
    std::snprintf(head, sizeof(head), "| %d | %lld |", u, static_cast<long long>(symbol[u]));
    md += head;
    for (size_t l = 0; l < label_names.size(); ++l) {
      int64_t best = -1, total = 0;
      size_t arg = 0;
      for (size_t v = 0; v < label_values[l].size(); ++v) {
        const int64_t c = joint[l][v * vocab + u];
        total += c;
        if (c > best) {
          best = c;
          arg = v;
        }
      }
      char cell[96];
      if (total == 0)
        std::snprintf(cell, sizeof(cell), " - |");
      else
        std::snprintf(cell, sizeof(cell), " %s (%.2f) |", label_values[l][arg].c_str(), static_cast<double>(best) / total);
      md += cell;
    }
    md += "\n";
  }
  if (silent > 0) md += "\nsilent: " + std::to_string(silent) + " of " + std::to_string(silent + spoken) + " agent-steps\n";
  return md;
}

}  // namespace infobot::comm
