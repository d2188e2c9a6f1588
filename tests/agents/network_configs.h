// tests/agents/network_configs.h — the network configurations the raw-buffer kernels serve, shared
// by kernels/workspace_test.cpp (Infer = forward) and a2c_kernels_test.cpp (gradient = autograd).
#pragma once

#include <utility>
#include <vector>

#include "agents/policy.h"

namespace infobot::testing {

struct NetConfig {
  const char* bottleneck;
  const char* prior;
  std::vector<int64_t> nvec;
  int box;
  int goal;
  int agents = 1;
  const char* critic = "local";

  // Observations [2, 9] (flattened by the mlp body).
  agents::NetworkShape Shape() const {
    agents::NetworkShape shape;
    shape.obs_shape = {2, 9};
    shape.goal_dim = goal;
    shape.nvec = nvec;
    shape.box_dim = box;
    shape.agents = agents;
    return shape;
  }
  agents::NetworkOptions Options() const {
    agents::NetworkOptions o;
    o.bottleneck = bottleneck;
    o.prior = prior;
    o.critic = critic;
    return o;
  }
};

// Bottleneck or none, both priors, discrete, Gaussian and mixed heads, no goal, the central critic.
inline std::vector<NetConfig> NetConfigs() {
  return {
      {"kl", "normal", {4}, 0, 2},      {"kl", "learned", {4}, 0, 2}, {"none", "normal", {5, 3}, 0, 3},
      {"kl", "normal", {5, 21}, 2, 10}, {"kl", "learned", {}, 3, 4},  {"none", "normal", {7}, 0, 0},
      {"kl", "learned", {5, 10}, 0, 10, 2, "central"}, {"none", "normal", {5}, 2, 6, 4, "central"},
  };
}

// Every configuration on every matmul backend (agents/kernels/gemm.h).
inline std::vector<std::pair<NetConfig, agents::kernels::Matmul>> NetConfigsByMatmul() {
  std::vector<std::pair<NetConfig, agents::kernels::Matmul>> out;
  for (size_t m = 0; m < agents::kernels::kMatmulNames.size(); ++m)
    for (const NetConfig& c : NetConfigs()) out.emplace_back(c, static_cast<agents::kernels::Matmul>(m));
  return out;
}

}  // namespace infobot::testing
