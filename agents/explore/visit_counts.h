// agents/explore/visit_counts.h — c(s), the visits of each exact observation, for the count and
// InfoBot bonuses (both divide by sqrt(c(s))).
#pragma once

#include <cstdint>
#include <unordered_map>

#include "agents/pch.h"

namespace infobot::agents {

// FNV-1a over the row's bytes: the key of an observation (exact match, as the paper's c(s)).
uint64_t HashRow(const float* data, int64_t n);

class VisitCounts {
 public:
  // 1 / sqrt(c(s)) for each row of obs [N, ...], with c(s) = visits so far starting at 1; then
  // counts this visit. Returns [N] float.
  torch::Tensor InverseSqrtAndCount(const torch::Tensor& obs);
  size_t size() const { return counts_.size(); }
  // As two int64 tensors "keys" and "counts" (sorted by key, so equal states save equal bytes).
  void Save(torch::serialize::OutputArchive& archive) const;
  void Load(torch::serialize::InputArchive& archive);

 private:
  std::unordered_map<uint64_t, int64_t> counts_;
};

}  // namespace infobot::agents
