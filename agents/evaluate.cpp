// agents/evaluate.cpp — see evaluate.h.
#include "agents/evaluate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "agents/trainer.h"
#include "core/error.h"
#include "scenarios/vector_env.h"

namespace infobot::agents {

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

EvalResult Evaluate(Policy policy, const scenarios::ScenarioPtr& scenario, const EvalOptions& o) {
  INFOBOT_CHECK(o.episodes >= 1 && o.num_envs >= 1);
  torch::NoGradGuard no_grad;
  const int B = std::min(o.episodes, o.num_envs);
  scenarios::VectorEnv env(scenario, B, o.seed, 1000000);
  EnvTensors io(env);
  if (io.shape().ToJson() != policy->shape().ToJson())
    throw RuntimeError("cannot evaluate on " + scenario->info().name + ": its spaces " + io.shape().ToJson().dump() +
                       " differ from the policy's " + policy->shape().ToJson().dump());
  at::Generator gen = at::detail::createCPUGenerator(SeedFor(o.seed, 77));
  const int rows = io.rows(), agents = env.info().num_agents();
  const size_t M = env.info().metric_names.size();
  if (o.withhold_messages) std::fill(env.delivery(), env.delivery() + static_cast<size_t>(B) * agents * agents, 0);
  env.Reset();
  torch::Tensor hidden;
  if (policy->recurrent()) hidden = torch::zeros({rows, policy->hidden_size()});
  EvalResult r;
  std::vector<double> metric_sum(M, 0.0);
  double ret = 0, len = 0, kl_sum = 0;
  // Utterance counting: agents with an utterance component, in a scenario with labels.
  const auto& info = env.info();
  const size_t L = info.label_names.size();
  UtteranceCounts& uc = r.utterances;
  int speaker_spec = -1;
  for (int a = 0; a < agents; ++a)
    if (info.agents[a].utterance_component >= 0) speaker_spec = a;
  if (L > 0 && speaker_spec >= 0) {
    const auto& spec = info.agents[speaker_spec];
    uc.label_names = info.label_names;
    uc.label_values = info.label_values;
    uc.vocab = spec.discrete_actions.nvec()[spec.utterance_component] - (spec.silent_symbol >= 0 ? 1 : 0);
    uc.symbol.assign(uc.vocab, 0);
    for (size_t l = 0; l < L; ++l) uc.joint.emplace_back(info.label_values[l].size() * uc.vocab, 0);
  }
  int64_t kl_count = 0;
  // Instance i contributes its first (episodes + i) / B episodes (as Stable-Baselines3's
  // evaluate_policy): taking the first episodes to finish overall would favour short episodes.
  std::vector<int> target(B), count(B, 0);
  for (int i = 0; i < B; ++i) target[i] = (o.episodes + i) / B;
  const int64_t max_steps = static_cast<int64_t>(env.info().max_episode_steps) * (o.episodes / B + 2) + 10;
  for (int64_t t = 0; t < max_steps && r.episodes < o.episodes; ++t) {
    torch::Tensor eps;
    if (!o.greedy && policy->has_bottleneck())
      eps = at::normal(0.0, 1.0, {rows, policy->z_dim()}, gen);
    const auto obs = io.Obs();
    const auto goal = o.filter ? o.filter->Apply(*policy, obs, io.Goal(), hidden) : io.Goal();
    auto out = policy->Infer(obs, goal, hidden, eps, /*with_value=*/false);
    kl_sum += out.kl.sum().item<double>();
    kl_count += rows;
    if (o.observe) {
      const auto kl = out.kl.to(torch::kFloat32).contiguous();
      const float* k = kl.data_ptr<float>();
      for (int i = 0; i < B; ++i)
        if (count[i] < target[i]) o.observe(i, count[i], env.env(i), k + static_cast<size_t>(i) * agents);
    }
    torch::Tensor d, c;
    if (o.greedy)
      out.dist.Mode(&d, &c);
    else
      out.dist.Sample(gen, &d, &c);
    if (!uc.empty()) {
      const auto acts = d.contiguous();
      const int64_t* ap = acts.data_ptr<int64_t>();
      const int64_t comps = acts.size(1);
      const int32_t* labels = env.labels();
      for (int i = 0; i < B; ++i)
        for (int a = 0; a < agents; ++a) {
          const auto& spec = info.agents[a];
          if (spec.utterance_component < 0) continue;
          const int64_t sym = ap[(static_cast<int64_t>(i) * agents + a) * comps + spec.utterance_component];
          if (sym == spec.silent_symbol) {
            ++uc.silent;
            continue;
          }
          ++uc.spoken;
          ++uc.symbol[sym];
          for (size_t l = 0; l < L; ++l) {
            const int32_t v = labels[(static_cast<size_t>(i) * agents + a) * L + l];
            if (v >= 0) ++uc.joint[l][v * uc.vocab + sym];
          }
        }
    }
    io.WriteActions(d, c);
    env.Step();
    if (policy->recurrent()) {
      hidden = out.hidden;
      auto done = io.Done().unsqueeze(1);
      hidden = hidden * (1 - done);
    }
    for (int i = 0; i < B && r.episodes < o.episodes; ++i) {
      if (!env.episode_done()[i] || count[i] >= target[i]) continue;
      ++count[i];
      ret += env.episode_return()[i];
      len += env.episode_length()[i];
      for (size_t m = 0; m < M; ++m) metric_sum[m] += env.episode_metrics()[i * M + m];
      ++r.episodes;
    }
  }
  INFOBOT_CHECK(r.episodes == o.episodes);
  if (o.filter) r.filter_stats = o.filter->TakeNamedStats();
  r.mean_return = ret / r.episodes;
  r.mean_length = len / r.episodes;
  r.mean_kl = kl_count > 0 ? kl_sum / static_cast<double>(kl_count) : 0.0;
  for (size_t m = 0; m < M; ++m) r.metrics.emplace_back(env.info().metric_names[m], metric_sum[m] / r.episodes);
  return r;
}

}  // namespace infobot::agents
