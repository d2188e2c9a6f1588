// agents/goal_provider.cpp — see goal_provider.h.
#include "agents/goal_provider.h"

#include "core/error.h"

namespace infobot::agents {

ValueBufferGoal::ValueBufferGoal(int64_t state_dim, int64_t capacity, bool lowest)
    : buffer_(torch::zeros({capacity, state_dim})), goal_(torch::zeros({state_dim})), capacity_(capacity),
      lowest_(lowest) {
  INFOBOT_CHECK(capacity > 0 && state_dim > 0);
}

void ValueBufferGoal::Add(const torch::Tensor& states) {
  const auto flat = states.flatten(1);
  INFOBOT_CHECK_EQ(flat.size(1), buffer_.size(1));
  for (int64_t i = 0; i < flat.size(0); ++i) {
    buffer_[next_].copy_(flat[i]);
    next_ = (next_ + 1) % capacity_;
    size_ = std::min(size_ + 1, capacity_);
  }
}

void ValueBufferGoal::Refresh(const std::function<torch::Tensor(const torch::Tensor&)>& value) {
  if (size_ == 0) return;
  torch::NoGradGuard no_grad;
  const auto states = buffer_.slice(0, 0, size_);
  const auto v = value(states);
  const int64_t k = (lowest_ ? v.argmin() : v.argmax()).item<int64_t>();
  goal_ = states[k].clone();
}

NetworkShape StateGoalShape(NetworkShape shape) {
  int d = 1;
  for (int s : shape.obs_shape) d *= s;
  shape.goal_dim = d;
  return shape;
}

}  // namespace infobot::agents
