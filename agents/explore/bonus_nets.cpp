// agents/explore/bonus_nets.cpp — see bonus_nets.h.
#include "agents/explore/bonus_nets.h"

#include <cmath>

#include "agents/checkpoint.h"
#include "core/error.h"

namespace infobot::agents {

namespace {
const char* kFile = "the bonus's state";  // how checkpoint.h's checks name what they read
}  // namespace

torch::nn::Sequential BonusMlp(int64_t in, const std::vector<int64_t>& hidden, int64_t out, at::Generator& gen) {
  torch::nn::Sequential net;
  torch::NoGradGuard no_grad;
  auto linear = [&](int64_t a, int64_t b) {
    torch::nn::Linear l(a, b);
    const double bound = 1.0 / std::sqrt(static_cast<double>(a));
    l->weight.copy_(at::rand({b, a}, gen) * (2 * bound) - bound);
    l->bias.copy_(at::rand({b}, gen) * (2 * bound) - bound);
    net->push_back(l);
  };
  for (int64_t h : hidden) {
    linear(in, h);
    net->push_back(torch::nn::ReLU());
    in = h;
  }
  linear(in, out);
  return net;
}

int64_t ActionFeatureSize(const std::vector<int64_t>& nvec, int box_dim) {
  int64_t n = box_dim;
  for (int64_t k : nvec) n += k;
  return n;
}

torch::Tensor ActionFeatures(const Transition& step, const std::vector<int64_t>& nvec) {
  std::vector<torch::Tensor> parts;
  for (size_t k = 0; k < nvec.size(); ++k)
    parts.push_back(torch::one_hot(step.discrete.select(1, static_cast<int64_t>(k)), nvec[k]).to(torch::kFloat32));
  if (step.box.defined() && step.box.size(1) > 0) parts.push_back(step.box.to(torch::kFloat32));
  if (parts.empty()) return torch::zeros({step.obs.size(0), 0});
  return torch::cat(parts, 1);
}

void SaveLearned(torch::serialize::OutputArchive& archive, torch::nn::Module& nets, torch::optim::Optimizer& optimizer,
                 const at::Generator& gen) {
  torch::serialize::OutputArchive n, o;
  nets.save(n);
  optimizer.save(o);
  archive.write("nets", n);
  archive.write("optimizer", o);
  archive.write("generator", gen.get_state());
}

void LoadLearned(torch::serialize::InputArchive& archive, torch::nn::Module& nets, torch::optim::Optimizer& optimizer,
                 at::Generator& gen) {
  LoadModule(archive, "nets", nets, kFile);
  LoadOptimizer(archive, "optimizer", optimizer, kFile);
  const auto state = ReadTensor(archive, "generator");
  const auto like = gen.get_state();
  if (state.scalar_type() != like.scalar_type() || state.sizes() != like.sizes())
    throw RuntimeError(std::string(kFile) + ": its generator's state in the checkpoint is not a CPU generator's (" +
                       std::to_string(state.numel()) + " values, expected " + std::to_string(like.numel()) + " bytes)");
  gen.set_state(state);
}

}  // namespace infobot::agents
