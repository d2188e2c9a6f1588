// agents/explore/count.h — the count-based bonus beta / sqrt(c(s)) (Strehl & Littman; the paper's
// count-based baseline), c(s) counting visits of the exact observation.
#pragma once

#include "agents/explore/bonus.h"
#include "agents/explore/visit_counts.h"

namespace infobot::agents {

class CountBonus : public Bonus {
 public:
  explicit CountBonus(double beta) : beta_(beta) {}
  std::string name() const override { return "count"; }
  torch::Tensor Reward(const torch::Tensor& obs, const torch::Tensor& goal) override;
  void Save(torch::serialize::OutputArchive& archive) const override { counts_.Save(archive); }
  void Load(torch::serialize::InputArchive& archive) override { counts_.Load(archive); }
  const VisitCounts& counts() const { return counts_; }

 private:
  double beta_;
  VisitCounts counts_;
};

}  // namespace infobot::agents
