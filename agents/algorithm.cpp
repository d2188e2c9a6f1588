// agents/algorithm.cpp — see algorithm.h.
#include "agents/algorithm.h"

#include <algorithm>

#include "core/error.h"

namespace infobot::agents {

AlgorithmRegistry& AlgorithmRegistry::Get() {
  static AlgorithmRegistry r;
  return r;
}

bool AlgorithmRegistry::Add(AlgorithmSpec spec) {
  INFOBOT_CHECK(Find(spec.name) == nullptr);  // two algorithms registered under one name
  specs_.push_back(std::move(spec));
  return true;
}

const AlgorithmSpec* AlgorithmRegistry::Find(const std::string& name) const {
  for (const auto& s : specs_)
    if (s.name == name) return &s;
  return nullptr;
}

std::vector<std::string> AlgorithmRegistry::Names() const {
  std::vector<std::string> out;
  for (const auto& s : specs_) out.push_back(s.name);
  std::sort(out.begin(), out.end());
  return out;
}

double ScheduledBeta(double beta, double warmup, int64_t budget, int64_t env_steps) {
  if (warmup <= 0) return beta;
  if (budget <= 0)
    throw RuntimeError("internal error: beta_warmup needs the run's budget (Agent::SetBudget) before the first update");
  const double ramp = warmup * static_cast<double>(budget);
  return beta * std::min(1.0, static_cast<double>(env_steps) / ramp);
}

void AddCommonOptions(scenarios::ParamTable* t, const CommonOptions& d) {
  t->Float("gamma", d.gamma, 0.0, 1.0, "discount factor")
      .Float("beta", d.beta, 0.0, 100.0, "weight of the bottleneck KL (0: the beta = 0 ablation)")
      .Float("beta_warmup", d.beta_warmup, 0.0, 1.0,
             "fraction of the budget over which beta rises linearly from 0 (0: beta from the start)")
      .Float("entropy_coef", d.entropy_coef, 0.0, 100.0, "entropy bonus weight")
      .Float("value_coef", d.value_coef, 0.0, 100.0, "value loss weight")
      .Float("max_grad_norm", d.max_grad_norm, 1e-6, 1e6, "gradient clipping norm")
      .Float("lr", d.lr, 1e-8, 1.0, "learning rate")
      .Int("episode_window", d.episode_window, 1, 100000, "episodes averaged in the reported statistics");
}

CommonOptions ReadCommonOptions(const scenarios::Params& p, uint64_t seed) {
  CommonOptions c;
  c.seed = seed;
  c.gamma = p.Float("gamma");
  c.beta = p.Float("beta");
  c.beta_warmup = p.Float("beta_warmup");
  c.entropy_coef = p.Float("entropy_coef");
  c.value_coef = p.Float("value_coef");
  c.max_grad_norm = p.Float("max_grad_norm");
  c.lr = p.Float("lr");
  c.episode_window = static_cast<int>(p.Int("episode_window"));
  return c;
}

}  // namespace infobot::agents
