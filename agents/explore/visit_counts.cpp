// agents/explore/visit_counts.cpp — see visit_counts.h.
#include "agents/explore/visit_counts.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "agents/checkpoint.h"

#include "core/error.h"

namespace infobot::agents {

uint64_t HashRow(const float* data, int64_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  for (int64_t i = 0; i < n * static_cast<int64_t>(sizeof(float)); ++i) h = (h ^ p[i]) * 0x100000001B3ull;
  return h;
}

torch::Tensor VisitCounts::InverseSqrtAndCount(const torch::Tensor& obs) {
  const auto flat = obs.flatten(1).to(torch::kFloat32).contiguous();
  const int64_t N = flat.size(0), D = flat.size(1);
  auto out = torch::empty({N});
  float* o = out.data_ptr<float>();
  for (int64_t i = 0; i < N; ++i) {
    int64_t& c = counts_.try_emplace(HashRow(flat.data_ptr<float>() + i * D, D), 1).first->second;
    o[i] = static_cast<float>(1.0 / std::sqrt(static_cast<double>(c)));
    ++c;
  }
  return out;
}

void VisitCounts::Save(torch::serialize::OutputArchive& archive) const {
  std::vector<std::pair<uint64_t, int64_t>> rows(counts_.begin(), counts_.end());
  std::sort(rows.begin(), rows.end());
  auto keys = torch::empty({static_cast<int64_t>(rows.size())}, torch::kInt64);
  auto counts = torch::empty({static_cast<int64_t>(rows.size())}, torch::kInt64);
  for (size_t i = 0; i < rows.size(); ++i) {
    int64_t k;
    std::memcpy(&k, &rows[i].first, sizeof k);
    keys.data_ptr<int64_t>()[i] = k;
    counts.data_ptr<int64_t>()[i] = rows[i].second;
  }
  archive.write("keys", keys);
  archive.write("counts", counts);
}

void VisitCounts::Load(torch::serialize::InputArchive& archive) {
  torch::Tensor keys, counts;
  archive.read("keys", keys);
  archive.read("counts", counts);
  CheckInStorage(keys, "the bonus's visit count keys"), CheckInStorage(counts, "the bonus's visit counts");
  keys = keys.contiguous(), counts = counts.contiguous();  // a file may hold any strides
  if (keys.dim() != 1 || counts.dim() != 1 || keys.numel() != counts.numel() || keys.scalar_type() != torch::kInt64 ||
      counts.scalar_type() != torch::kInt64)
    throw RuntimeError("the bonus's visit counts in the checkpoint are malformed (keys " +
                       std::to_string(keys.numel()) + ", counts " + std::to_string(counts.numel()) + ")");
  counts_.clear();
  for (int64_t i = 0; i < keys.numel(); ++i) {
    const int64_t c = counts.data_ptr<int64_t>()[i];
    if (c < 1) throw RuntimeError("the bonus's visit counts in the checkpoint hold a count below 1");
    uint64_t k;
    std::memcpy(&k, keys.data_ptr<int64_t>() + i, sizeof k);
    counts_[k] = c;
  }
}

}  // namespace infobot::agents
