// agents/explore/count.cpp — see count.h.
#include "agents/explore/count.h"

namespace infobot::agents {

torch::Tensor CountBonus::Reward(const torch::Tensor& obs, const torch::Tensor&) {
  return beta_ * counts_.InverseSqrtAndCount(obs);
}

}  // namespace infobot::agents
