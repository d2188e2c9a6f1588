// agents/explore/infobot.h — the InfoBot transfer bonus (Goyal et al. 2019, Algorithm 1):
// beta * KL(p_enc(z|s,g) || q(z|s)) / sqrt(c(s)) from an encoder (and prior) frozen from a
// training checkpoint; c(s) as in CountBonus. `counts` false drops the division: beta * KL alone,
// the decision-state ablation. The frozen network is not state (it is reread from its checkpoint);
// the visit counts are.
#pragma once

#include "agents/explore/bonus.h"
#include "agents/explore/visit_counts.h"
#include "agents/policy.h"

namespace infobot::agents {

class InfoBotBonus : public Bonus {
 public:
  InfoBotBonus(Policy frozen, double beta, bool counts = true, VisitCounts keys = {}, bool with_goal = false)
      : frozen_(std::move(frozen)), beta_(beta), use_counts_(counts), with_goal_(with_goal), counts_(std::move(keys)) {}
  // Loads the bottleneck of a checkpoint's policy. `shape` must match the checkpoint's.
  static Policy FrozenEncoder(const std::string& path, const NetworkShape& shape);
  static std::shared_ptr<InfoBotBonus> FromCheckpoint(const std::string& path, const NetworkShape& shape, double beta) {
    return std::make_shared<InfoBotBonus>(FrozenEncoder(path, shape), beta);
  }
  // The name its checkpoints have always carried (agent.bonus's type is "infobot").
  std::string name() const override { return "infobot_kl"; }
  torch::Tensor Reward(const Transition& step) override;
  void Update() override;
  std::vector<std::pair<std::string, double>> Stats() const override;
  void Save(torch::serialize::OutputArchive& archive) const override { counts_.Save(archive); }
  void Load(torch::serialize::InputArchive& archive) override { counts_.Load(archive); }

 private:
  Policy frozen_;
  double beta_;
  bool use_counts_, with_goal_;  // with_goal: c(s) counts the observation with the goal
  VisitCounts counts_;
  double kl_sum_ = 0;  // the current rollout's summed KL and rows (Stats' bonus_kl: the last rollout's mean)
  int64_t kl_rows_ = 0;
  double last_kl_ = 0;
};

}  // namespace infobot::agents
