// agents/explore/visit_counts.cpp — see visit_counts.h.
#include "agents/explore/visit_counts.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "agents/checkpoint.h"

#include "core/error.h"

namespace infobot::agents {

namespace {
std::string ShapeText(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t d = 0; d < t.dim(); ++d) s += (d ? ", " : "") + std::to_string(t.size(d));
  return s + "]";
}
}  // namespace

uint64_t HashRow(const float* data, int64_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  for (int64_t i = 0; i < n * static_cast<int64_t>(sizeof(float)); ++i) h = (h ^ p[i]) * 0x100000001B3ull;
  return h;
}

torch::Tensor CountedState(const torch::Tensor& obs, const torch::Tensor& goal, bool with_goal) {
  const auto flat = obs.flatten(1).to(torch::kFloat32);
  if (!with_goal || !goal.defined() || goal.size(1) == 0) return flat;
  return torch::cat({flat, goal.to(torch::kFloat32)}, 1);
}

VisitCounts VisitCounts::SimHash(int64_t dim, int bits, uint64_t seed) {
  INFOBOT_CHECK(bits >= 1 && bits <= 64 && dim >= 1);
  VisitCounts v;
  auto gen = at::make_generator<at::CPUGeneratorImpl>(seed);
  v.projection_ = torch::randn({bits, dim}, gen);
  return v;
}

std::vector<uint64_t> VisitCounts::Keys(const torch::Tensor& obs) const {
  const auto flat = obs.flatten(1).to(torch::kFloat32).contiguous();
  const int64_t N = flat.size(0), D = flat.size(1);
  std::vector<uint64_t> keys(static_cast<size_t>(N));
  if (!simhash()) {
    for (int64_t i = 0; i < N; ++i) keys[i] = HashRow(flat.data_ptr<float>() + i * D, D);
    return keys;
  }
  if (D != projection_.size(1))
    throw RuntimeError("SimHash keys: observations of " + std::to_string(D) + " values, the projection was drawn for " +
                       std::to_string(projection_.size(1)));
  const auto proj = torch::matmul(flat, projection_.t()).contiguous();  // [N, bits]
  const int64_t bits = projection_.size(0);
  for (int64_t i = 0; i < N; ++i) {
    uint64_t k = 0;
    for (int64_t b = 0; b < bits; ++b)
      if (proj.data_ptr<float>()[i * bits + b] > 0) k |= uint64_t{1} << b;
    keys[i] = k;
  }
  return keys;
}

torch::Tensor VisitCounts::InverseSqrtAndCount(const torch::Tensor& obs) {
  const auto keys = Keys(obs);
  const int64_t N = static_cast<int64_t>(keys.size());
  auto out = torch::empty({N});
  float* o = out.data_ptr<float>();
  for (int64_t i = 0; i < N; ++i) {
    int64_t& c = counts_.try_emplace(keys[i], 1).first->second;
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
  if (simhash()) archive.write("projection", projection_);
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
  if (simhash()) {
    torch::Tensor projection;
    if (!archive.try_read("projection", projection))
      throw RuntimeError("the bonus's state in the checkpoint has exact visit counts; this run counts SimHash keys");
    CheckInStorage(projection, "the bonus's SimHash projection");
    if (projection.sizes() != projection_.sizes() || projection.scalar_type() != torch::kFloat32)
      throw RuntimeError("the bonus's SimHash projection in the checkpoint is " + ShapeText(projection) +
                         "; this run's is " + ShapeText(projection_) + " (another \"bits\" or observation size)");
    if (!torch::isfinite(projection).all().item<bool>())
      throw RuntimeError("the bonus's SimHash projection in the checkpoint holds non-finite values");
    projection_ = projection.contiguous().clone();
  } else {
    torch::Tensor projection;
    if (archive.try_read("projection", projection))
      throw RuntimeError("the bonus's state in the checkpoint counts SimHash keys; this run counts exact observations");
  }
  counts_.clear();
  for (int64_t i = 0; i < keys.numel(); ++i) {
    const int64_t c = counts.data_ptr<int64_t>()[i];
    if (c < 1) throw RuntimeError("the bonus's visit counts in the checkpoint hold a count below 1");
    uint64_t k;
    std::memcpy(&k, keys.data_ptr<int64_t>() + i, sizeof k);
    if (!counts_.emplace(k, c).second) throw RuntimeError("the bonus's visit counts in the checkpoint repeat a key");
  }
}

}  // namespace infobot::agents
