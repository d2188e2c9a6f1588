// agents/explore/bonus_nets.h — what the learned bonuses (icm.h, rnd.h, vime.h) share: their MLPs,
// the action features, and their state in a checkpoint (networks, Adam moments, the generator).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "agents/explore/bonus.h"

namespace infobot::agents {

// in -> [hidden, ReLU] per entry of `hidden` -> out (linear). Every weight and bias drawn from
// gen, uniform in +-1/sqrt(fan_in) (torch::nn::Linear's default bounds), so a bonus's networks
// depend on its own seed only.
torch::nn::Sequential BonusMlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out, at::Generator& gen);

// [N, sum(nvec) + D]: the one-hot of each discrete component (nvec its sizes) beside the box actions.
torch::Tensor ActionFeatures(const Transition& step, const std::vector<int64_t>& nvec);
int64_t ActionFeatureSize(const std::vector<int64_t>& nvec, int box_dim);

// A learned bonus's networks, optimiser and generator under `key`s of one archive, and back
// (checkpoint.h's checks: shapes and dtypes must be this run's, values finite).
void SaveLearned(torch::serialize::OutputArchive& archive, torch::nn::Module& nets, torch::optim::Optimizer& optimizer,
                 const at::Generator& gen);
void LoadLearned(torch::serialize::InputArchive& archive, torch::nn::Module& nets, torch::optim::Optimizer& optimizer,
                 at::Generator& gen);

}  // namespace infobot::agents
