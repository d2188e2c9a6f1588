// agents/goal_provider.cpp — see goal_provider.h.
#include "agents/goal_provider.h"

#include <cmath>
#include <cstring>

#include "agents/checkpoint.h"
#include "core/error.h"

namespace infobot::agents {

ValueBufferGoal::ValueBufferGoal(int64_t state_dim, int64_t capacity, bool lowest, int64_t refresh)
    : buffer_(torch::zeros({capacity, state_dim})),
      goal_(torch::zeros({state_dim})),
      seen_(static_cast<size_t>(capacity), 0),
      capacity_(capacity),
      refresh_(refresh),
      lowest_(lowest) {
  INFOBOT_CHECK(capacity > 0 && state_dim > 0 && refresh > 0);
}

void ValueBufferGoal::Add(const torch::Tensor& states, int64_t step) {
  const auto flat = states.flatten(1).to(torch::kFloat32).contiguous();
  const int64_t D = buffer_.size(1);
  INFOBOT_CHECK_EQ(flat.size(1), D);
  const float* src = flat.data_ptr<float>();
  float* dst = buffer_.data_ptr<float>();
  for (int64_t i = 0; i < flat.size(0); ++i) {
    std::memcpy(dst + next_ * D, src + i * D, sizeof(float) * static_cast<size_t>(D));
    seen_[static_cast<size_t>(next_)] = step;
    next_ = (next_ + 1) % capacity_;
    size_ = std::min(size_ + 1, capacity_);
  }
}

bool ValueBufferGoal::Due(int64_t step) const { return !chosen() || step / refresh_ != chosen_step_ / refresh_; }

void ValueBufferGoal::Refresh(const std::function<torch::Tensor(const torch::Tensor&)>& value, int64_t step) {
  if (size_ == 0) return;
  torch::NoGradGuard no_grad;
  const auto states = buffer_.slice(0, 0, size_);
  const auto v = value(states);
  const int64_t k = (lowest_ ? v.argmin() : v.argmax()).item<int64_t>();
  goal_ = states[k].clone();
  value_ = v[k].item<double>();
  chosen_step_ = step;
  chosen_seen_ = seen_[static_cast<size_t>(k)];
}

std::vector<std::pair<std::string, double>> ValueBufferGoal::Stats(int64_t step) const {
  if (!chosen()) return {};
  return {{"goal_value", value_}, {"goal_age", static_cast<double>(step - chosen_seen_)}};
}

void ValueBufferGoal::Save(torch::serialize::OutputArchive& archive) const {
  archive.write("states", buffer_.slice(0, 0, size_).clone());
  archive.write("seen", torch::from_blob(const_cast<int64_t*>(seen_.data()), {size_}, torch::kInt64).clone());
  archive.write("goal", goal_);
  archive.write("position", torch::tensor({size_, next_, chosen_step_, chosen_seen_}, torch::kInt64));
  archive.write("value", torch::tensor({value_}, torch::kFloat64));
}

void ValueBufferGoal::Load(torch::serialize::InputArchive& archive, const std::string& file) {
  const int64_t D = buffer_.size(1);
  const auto states = ReadTensor(archive, "states");
  const auto seen = ReadTensor(archive, "seen");
  const auto position = ReadTensor(archive, "position");
  const auto value = ReadTensor(archive, "value");
  const auto goal = ReadLike(archive, "goal", goal_, file);
  const std::string what = file + " holds a goal buffer that does not fit this run";
  if (states.scalar_type() != torch::kFloat32 || states.dim() != 2 || states.size(1) != D ||
      states.size(0) > capacity_ || seen.scalar_type() != torch::kInt64 || seen.dim() != 1 ||
      seen.size(0) != states.size(0) || position.scalar_type() != torch::kInt64 || position.numel() != 4 ||
      value.scalar_type() != torch::kFloat64 || value.numel() != 1)
    throw RuntimeError(what + " (expected at most " + std::to_string(capacity_) + " states of " + std::to_string(D) +
                       " values, with their steps, position and value)");
  const int64_t n = states.size(0), next = position[1].item<int64_t>();
  if (position[0].item<int64_t>() != n || next < 0 || next >= capacity_ || (n < capacity_ && next != n) ||
      position[2].item<int64_t>() < -1 || !std::isfinite(value.item<double>()) ||
      (n > 0 && !torch::isfinite(states).all().item<bool>()))
    throw RuntimeError(what + " (its position, selection or values are out of range)");
  if (n > 0) buffer_.narrow(0, 0, n).copy_(states);
  std::memcpy(seen_.data(), seen.data_ptr<int64_t>(), sizeof(int64_t) * static_cast<size_t>(n));
  size_ = n;
  next_ = next;
  goal_ = goal.clone();
  chosen_step_ = position[2].item<int64_t>();
  chosen_seen_ = position[3].item<int64_t>();
  value_ = value.item<double>();
}

NetworkShape StateGoalShape(NetworkShape shape) {
  int d = 1;
  for (int s : shape.obs_shape) d *= s;
  shape.goal_dim = d;
  shape.vocabulary = 0;  // the goal is now the state, never an instruction
  return shape;
}

}  // namespace infobot::agents
