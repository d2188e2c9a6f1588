// agents/explore/icm.cpp — see icm.h.
#include "agents/explore/icm.h"

#include "core/error.h"

namespace infobot::agents {

namespace {

// The rollout's transitions as one batch.
Transition Concat(const std::vector<Transition>& steps) {
  auto cat = [&](torch::Tensor Transition::*f) {
    std::vector<torch::Tensor> parts;
    for (const auto& s : steps) parts.push_back(s.*f);
    return torch::cat(parts, 0);
  };
  Transition b;
  b.obs = cat(&Transition::obs), b.next_obs = cat(&Transition::next_obs), b.discrete = cat(&Transition::discrete);
  b.box = cat(&Transition::box), b.done = cat(&Transition::done), b.goal = cat(&Transition::goal);
  return b;
}

}  // namespace

IcmBonus::IcmBonus(int64_t obs_dim, std::vector<int64_t> nvec, int box_dim, const IcmOptions& options)
    : options_(options), nvec_(std::move(nvec)), box_dim_(box_dim),
      gen_(at::make_generator<at::CPUGeneratorImpl>(options.seed)), nets_(std::make_shared<Nets>()) {
  const int64_t F = options.feature_dim, H = options.hidden, A = ActionFeatureSize(nvec_, box_dim_);
  if (A == 0) throw ConfigError("/agent/bonus/type", "the icm bonus needs actions to predict; this scenario has none");
  nets_->phi = nets_->register_module("phi", BonusMlp(obs_dim, {H}, F, gen_));
  nets_->inverse = nets_->register_module("inverse", BonusMlp(2 * F, {H}, A, gen_));
  nets_->forward = nets_->register_module("forward", BonusMlp(F + A, {H}, F, gen_));
  optimizer_ = std::make_unique<torch::optim::Adam>(nets_->parameters(), torch::optim::AdamOptions(options.lr));
}

torch::Tensor IcmBonus::ForwardError(const Transition& b) {
  const auto phi = nets_->phi->forward(b.obs.flatten(1));
  const auto phi_next = nets_->phi->forward(b.next_obs.flatten(1));
  const auto f = nets_->forward->forward(torch::cat({phi, ActionFeatures(b, nvec_)}, 1));
  return 0.5 * (f - phi_next).pow(2).sum(1);
}

std::pair<torch::Tensor, torch::Tensor> IcmBonus::Losses(const Transition& b) {
  const auto phi = nets_->phi->forward(b.obs.flatten(1));
  const auto phi_next = nets_->phi->forward(b.next_obs.flatten(1));
  const auto f = nets_->forward->forward(torch::cat({phi, ActionFeatures(b, nvec_)}, 1));
  const auto forward = (0.5 * (f - phi_next).pow(2).sum(1)).mean();
  const auto pred = nets_->inverse->forward(torch::cat({phi, phi_next}, 1));
  auto inverse = torch::zeros({});
  int64_t at = 0;
  for (size_t k = 0; k < nvec_.size(); ++k) {  // one softmax per discrete component
    inverse = inverse + torch::nn::functional::cross_entropy(pred.narrow(1, at, nvec_[k]), b.discrete.select(1, k));
    at += nvec_[k];
  }
  if (box_dim_ > 0) inverse = inverse + (pred.narrow(1, at, box_dim_) - b.box).pow(2).sum(1).mean();
  return {forward, inverse};
}

torch::Tensor IcmBonus::Reward(const Transition& step) {
  rollout_.push_back(step);
  torch::NoGradGuard no_grad;
  return options_.eta * ForwardError(step);
}

void IcmBonus::Update() {
  if (rollout_.empty()) return;
  const Transition batch = Concat(rollout_);
  rollout_.clear();
  for (int e = 0; e < options_.epochs; ++e) {
    auto [forward, inverse] = Losses(batch);
    const auto loss = (1 - options_.forward_weight) * inverse + options_.forward_weight * forward;
    if (!std::isfinite(loss.item<double>())) throw RuntimeError("the icm bonus's loss is not finite (lower its \"lr\")");
    optimizer_->zero_grad();
    loss.backward();
    optimizer_->step();
    forward_loss_ = forward.item<double>(), inverse_loss_ = inverse.item<double>();
  }
}

std::vector<std::pair<std::string, double>> IcmBonus::Stats() const {
  return {{"icm_forward", forward_loss_}, {"icm_inverse", inverse_loss_}};
}

void IcmBonus::Save(torch::serialize::OutputArchive& archive) const {
  INFOBOT_CHECK(rollout_.empty());  // checkpoints are written between updates
  SaveLearned(archive, *nets_, *optimizer_, gen_);
}

void IcmBonus::Load(torch::serialize::InputArchive& archive) { LoadLearned(archive, *nets_, *optimizer_, gen_); }

}  // namespace infobot::agents
