// agents/explore/infobot.cpp — see infobot.h.
#include "agents/explore/infobot.h"

#include "agents/checkpoint.h"
#include "core/error.h"

namespace infobot::agents {

Policy InfoBotBonus::FrozenEncoder(const std::string& path, const NetworkShape& shape) {
  torch::serialize::InputArchive archive;
  const Json meta = OpenCheckpoint(path, "encoder checkpoint", &archive);
  if (!meta.contains("network") || !meta.contains("shape"))
    throw RuntimeError("encoder checkpoint " + path + " has no network description in its metadata");
  const NetworkOptions options = NetworkOptions::FromJson(meta["network"], "/checkpoint/network");
  const Json norm = meta.contains("obs_norm") ? meta["obs_norm"] : Json(false);
  if (!norm.is_boolean())
    throw RuntimeError("encoder checkpoint " + path + " has malformed metadata: its obs_norm is " + norm.dump() +
                       ", expected true or false");
  if (norm.get<bool>())
    throw RuntimeError("encoder checkpoint " + path + " was trained on normalised observations (ppo normalize_obs); "
                       "the bonus reads raw ones: train the encoder without normalize_obs");
  if (options.bottleneck != "kl") throw RuntimeError("encoder checkpoint " + path + " has no bottleneck to transfer");
  if (meta["shape"] != shape.ToJson())
    throw RuntimeError("encoder checkpoint " + path + " was trained on observations/goals " + meta["shape"].dump() +
                       "; this task has " + shape.ToJson().dump());
  Policy frozen(shape, options);
  ReadEntries("encoder checkpoint " + path, [&] { LoadModule(archive, "policy", *frozen, "encoder checkpoint " + path); });
  frozen->eval();
  for (auto& p : frozen->parameters()) p.set_requires_grad(false);
  return frozen;
}

torch::Tensor InfoBotBonus::Reward(const Transition& step) {
  torch::NoGradGuard no_grad;
  torch::Tensor hidden;
  if (frozen_->recurrent()) hidden = torch::zeros({step.obs.size(0), frozen_->hidden_size()});
  const auto kl = frozen_->forward(step.obs, step.goal, hidden, torch::Tensor()).kl;
  kl_sum_ += kl.sum().item<double>();
  kl_rows_ += kl.size(0);
  if (!use_counts_) return beta_ * kl;
  return beta_ * kl * counts_.InverseSqrtAndCount(CountedState(step.obs, step.goal, with_goal_));
}

void InfoBotBonus::Update() {
  last_kl_ = kl_rows_ ? kl_sum_ / static_cast<double>(kl_rows_) : 0.0;
  kl_sum_ = 0, kl_rows_ = 0;
}

std::vector<std::pair<std::string, double>> InfoBotBonus::Stats() const {
  return {{"bonus_states", static_cast<double>(counts_.size())}, {"bonus_kl", last_kl_}};
}

}  // namespace infobot::agents
