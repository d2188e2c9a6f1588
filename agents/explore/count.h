// agents/explore/count.h — the count-based bonus beta / sqrt(c(s)) (Strehl & Littman; the paper's
// count-based baseline), c(s) counting visits of the observation's key (visit_counts.h: exact, or
// SimHash for large state spaces) the action was taken from.
#pragma once

#include "agents/explore/bonus.h"
#include "agents/explore/visit_counts.h"

namespace infobot::agents {

class CountBonus : public Bonus {
 public:
  // with_goal: c(s) counts the observation with the goal channel (agent.bonus.state "obs_goal").
  explicit CountBonus(double beta, VisitCounts counts = {}, bool with_goal = false)
      : beta_(beta), with_goal_(with_goal), counts_(std::move(counts)) {}
  std::string name() const override { return "count"; }
  torch::Tensor Reward(const Transition& step) override {
    return beta_ * counts_.InverseSqrtAndCount(CountedState(step.obs, step.goal, with_goal_));
  }
  std::vector<std::pair<std::string, double>> Stats() const override {
    return {{"bonus_states", static_cast<double>(counts_.size())}};
  }
  void Save(torch::serialize::OutputArchive& archive) const override { counts_.Save(archive); }
  void Load(torch::serialize::InputArchive& archive) override { counts_.Load(archive); }
  const VisitCounts& counts() const { return counts_; }

 private:
  double beta_;
  bool with_goal_;
  VisitCounts counts_;
};

}  // namespace infobot::agents
