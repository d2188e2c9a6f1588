// agents/explore/infobot.h — the InfoBot transfer bonus (Goyal et al. 2019, Algorithm 1):
// beta * KL(p_enc(z|s,g) || q(z|s)) / sqrt(c(s)) from an encoder (and prior) frozen from a
// training checkpoint; c(s) as in CountBonus. The frozen network is not state (it is reread from
// its checkpoint); the visit counts are.
#pragma once

#include "agents/explore/bonus.h"
#include "agents/explore/visit_counts.h"
#include "agents/policy.h"

namespace infobot::agents {

class InfoBotBonus : public Bonus {
 public:
  InfoBotBonus(Policy frozen, double beta) : frozen_(std::move(frozen)), beta_(beta) {}
  // Loads the bottleneck of a checkpoint's policy. `shape` must match the checkpoint's.
  static std::shared_ptr<InfoBotBonus> FromCheckpoint(const std::string& path, const NetworkShape& shape, double beta);
  std::string name() const override { return "infobot_kl"; }
  torch::Tensor Reward(const torch::Tensor& obs, const torch::Tensor& goal) override;
  void Save(torch::serialize::OutputArchive& archive) const override { counts_.Save(archive); }
  void Load(torch::serialize::InputArchive& archive) override { counts_.Load(archive); }

 private:
  Policy frozen_;
  double beta_;
  VisitCounts counts_;
};

}  // namespace infobot::agents
