// agents/agent.cpp — see agent.h.
#include "agents/agent.h"

namespace infobot::agents {

void AddWindowMeans(const std::deque<EpisodeRecord>& window, const std::vector<std::string>& names, UpdateStats* s) {
  if (window.empty()) return;
  std::vector<double> m(names.size(), 0.0);
  for (const auto& e : window) {
    s->mean_return += e.ret;
    s->mean_length += e.length;
    for (size_t k = 0; k < names.size(); ++k) m[k] += e.metrics[k];
  }
  const double n = static_cast<double>(window.size());
  s->mean_return /= n;
  s->mean_length /= n;
  for (size_t k = 0; k < names.size(); ++k) s->episode_metrics.emplace_back(names[k], m[k] / n);
}

}  // namespace infobot::agents
