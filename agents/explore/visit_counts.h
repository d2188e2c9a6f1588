// agents/explore/visit_counts.h — c(s), the visits of each state key, for the count and InfoBot
// bonuses (both divide by sqrt(c(s))). The key is the exact observation (the paper's c(s)) or
// SimHash's k-bit code sign(A * phi(s)) (Tang et al. 2017: A a fixed [k, D] standard-normal
// matrix, phi(s) the flattened observation), which merges observations that are close.
#pragma once

#include <cstdint>
#include <unordered_map>
#include <vector>

#include "agents/pch.h"

namespace infobot::agents {

// FNV-1a over the row's bytes: the key of an observation (exact match, as the paper's c(s)).
uint64_t HashRow(const float* data, int64_t n);

// [N, D(+G)]: what c(s) counts of a row, its flattened observation, with the goal row beside it
// when `with_goal` (agent.bonus.state "obs_goal").
torch::Tensor CountedState(const torch::Tensor& obs, const torch::Tensor& goal, bool with_goal);

class VisitCounts {
 public:
  VisitCounts() = default;  // exact keys
  // SimHash keys of `bits` bits (1..64) for observations of `dim` floats; A drawn from `seed`.
  static VisitCounts SimHash(int64_t dim, int bits, uint64_t seed);

  // [N] uint64 keys of obs [N, ...].
  std::vector<uint64_t> Keys(const torch::Tensor& obs) const;
  // 1 / sqrt(c(s)) for each row of obs [N, ...], with c(s) = visits so far starting at 1; then
  // counts this visit. Returns [N] float.
  torch::Tensor InverseSqrtAndCount(const torch::Tensor& obs);
  size_t size() const { return counts_.size(); }  // distinct keys seen
  bool simhash() const { return projection_.defined(); }
  // "keys" and "counts" as int64 tensors (sorted by key, so equal states save equal bytes), and
  // SimHash's "projection" [bits, dim].
  void Save(torch::serialize::OutputArchive& archive) const;
  void Load(torch::serialize::InputArchive& archive);

 private:
  torch::Tensor projection_;  // [bits, dim] float, SimHash's A; undefined for exact keys
  std::unordered_map<uint64_t, int64_t> counts_;
};

}  // namespace infobot::agents
