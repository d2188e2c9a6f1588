// agents/explore/rnd.cpp — see rnd.h.
#include "agents/explore/rnd.h"

#include "core/error.h"

namespace infobot::agents {

RndBonus::RndBonus(int64_t obs_dim, int64_t rows, const RndOptions& options)
    : options_(options), gen_(at::make_generator<at::CPUGeneratorImpl>(options.seed)), nets_(std::make_shared<Nets>()) {
  const int64_t F = options.feature_dim, H = options.hidden;
  nets_->target = nets_->register_module("target", BonusMlp(obs_dim, {H}, F, gen_));
  nets_->predictor = nets_->register_module("predictor", BonusMlp(obs_dim, {H, H}, F, gen_));
  nets_->obs_norm = nets_->register_module("obs_norm", RunningNorm(std::vector<int64_t>{obs_dim}, options.obs_clip));
  nets_->return_norm = nets_->register_module("return_norm", RunningNorm(std::vector<int64_t>{}, 1e30));
  nets_->returns = nets_->register_buffer("returns", torch::zeros({rows}, torch::kFloat64));
  for (auto& p : nets_->target->parameters()) p.set_requires_grad(false);
  optimizer_ = std::make_unique<torch::optim::Adam>(nets_->predictor->parameters(), torch::optim::AdamOptions(options.lr));
}

torch::Tensor RndBonus::Error(const torch::Tensor& obs) {
  const auto x = nets_->obs_norm->Normalise(obs.flatten(1).to(torch::kFloat32));
  return 0.5 * (nets_->predictor->forward(x) - nets_->target->forward(x)).pow(2).sum(1);
}

torch::Tensor RndBonus::Reward(const Transition& step) {
  torch::NoGradGuard no_grad;
  const auto next = step.next_obs.flatten(1).to(torch::kFloat32);
  rollout_.push_back(next);
  nets_->obs_norm->Update(next);
  const auto raw = Error(next);
  raw_sum_ += raw.sum().item<double>(), raw_rows_ += raw.size(0);
  // RND's reward normalisation: the running variance of the discounted intrinsic returns.
  const auto rows = step.rows.defined() ? step.rows : torch::arange(raw.size(0), torch::kInt64);
  const auto ret = nets_->returns.index_select(0, rows) * options_.gamma + raw.to(torch::kFloat64);
  nets_->returns.index_copy_(0, rows, ret);
  nets_->return_norm->Update(ret);
  return options_.beta * nets_->return_norm->Scale(raw);
}

void RndBonus::Update() {
  if (rollout_.empty()) return;
  const auto batch = torch::cat(rollout_, 0);
  rollout_.clear();
  for (int e = 0; e < options_.epochs; ++e) {
    const auto loss = Error(batch).mean();
    if (!std::isfinite(loss.item<double>())) throw RuntimeError("the rnd bonus's predictor loss is not finite (lower its \"lr\")");
    optimizer_->zero_grad();
    loss.backward();
    optimizer_->step();
    loss_ = loss.item<double>();
  }
  raw_ = raw_rows_ ? raw_sum_ / static_cast<double>(raw_rows_) : 0.0;
  raw_sum_ = 0, raw_rows_ = 0;
}

std::vector<std::pair<std::string, double>> RndBonus::Stats() const { return {{"rnd_loss", loss_}, {"rnd_raw", raw_}}; }

void RndBonus::Save(torch::serialize::OutputArchive& archive) const {
  INFOBOT_CHECK(rollout_.empty());  // checkpoints are written between updates
  SaveLearned(archive, *nets_, *optimizer_, gen_);
}

void RndBonus::Load(torch::serialize::InputArchive& archive) {
  LoadLearned(archive, *nets_, *optimizer_, gen_);
  for (const RunningNorm* n : {&nets_->obs_norm, &nets_->return_norm})
    if (!((*n)->count() > 0) || ((*n)->var() < 0).any().item<bool>())
      throw RuntimeError("the rnd bonus's running statistics in the checkpoint hold a count <= 0 or a negative variance");
}

}  // namespace infobot::agents
