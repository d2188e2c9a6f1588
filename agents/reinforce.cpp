// agents/reinforce.cpp — see reinforce.h. The whole algorithm is Update(): episodes, returns, step.
#include "agents/reinforce.h"

#include <algorithm>
#include <chrono>

#include "agents/trainer_registry.h"

namespace infobot::agents {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

Reinforce::Reinforce(scenarios::VectorEnv& env, Policy policy, const ReinforceOptions& options)
    : Trainer(env, std::move(policy), options.common), options_(options) {
  optimizer_ =
      std::make_unique<torch::optim::Adam>(OptimizerParams(), torch::optim::AdamOptions(options.common.lr));
}

// Longer than about 80 lines on purpose: the whole algorithm, rollout to optimiser step, reads top
// to bottom in one function (CleanRL's habit).
UpdateStats Reinforce::Update() {
  using Clock = std::chrono::steady_clock;
  UpdateStats stats;
  BeginUpdate();
  const int64_t N = io_.rows();
  const double gamma = common_.gamma, beta = Beta();
  const int limit = env_.info().max_episode_steps;

  // 1. One complete episode per row: reset, then step until every instance has ended once.
  auto t0 = Clock::now();
  env_.Reset();
  obs_ = io_.Obs();
  goal_ = CurrentGoal();
  if (hidden_.defined()) hidden_.zero_();
  stats.seconds_env += Since(t0);
  const torch::Tensor h0 = hidden_.defined() ? hidden_.clone() : torch::Tensor();
  std::vector<torch::Tensor> obs, goal, eps, disc, cont, rewards, alive;
  torch::Tensor live = torch::ones({N});
  for (int t = 0; t < limit && live.any().item<bool>(); ++t) {
    t0 = Clock::now();
    torch::Tensor d, c, kl, next_hidden;
    {
      torch::NoGradGuard no_grad;
      const auto e = Noise(N);
      auto out = policy_->Infer(obs_, goal_, hidden_, e);
      Sample(out, &d, &c);
      kl = out.kl;
      next_hidden = out.hidden;
      eps.push_back(e);
    }
    obs.push_back(obs_);
    goal.push_back(goal_);
    disc.push_back(d);
    cont.push_back(c);
    alive.push_back(live);
    stats.seconds_forward += Since(t0);

    t0 = Clock::now();
    io_.WriteActions(d, c);
    env_.Step();
    auto r = io_.Reward();
    const auto done = io_.Done();
    io_.CollectEpisodes(&episode_log_, common_.episode_window, &episodes_);
    stats.seconds_env += Since(t0);
    if (bonus_) r = r + StepBonus(obs_, goal_, r, live, 1, &stats);
    rewards.push_back((r - beta * kl) * live);  // the modified reward, zero after the episode's end
    env_steps_ += static_cast<int64_t>(live.sum().item<double>()) / std::max(1, env_.info().num_agents());
    live = live * (1.0 - done);
    if (next_hidden.defined()) hidden_ = next_hidden;  // no reset needed: later steps are masked
    obs_ = io_.Obs();
    if (goal_provider_) goal_provider_->Add(obs_, env_steps_);
    goal_ = CurrentGoal();
  }
  const int T = static_cast<int>(rewards.size());
  stats.bonus /= std::max(1, T);  // StepBonus summed the per-step means
  UpdateBonus(&stats);

  // 2. Discounted returns of the modified rewards.
  t0 = Clock::now();
  std::vector<torch::Tensor> returns(T);
  torch::Tensor R = torch::zeros({N});
  for (int t = T - 1; t >= 0; --t) {
    R = rewards[t] + gamma * R;
    returns[t] = R;
  }

  // 3. The paper's update, with the value baseline and the direct KL term.
  const auto out = policy_->Sequence(torch::stack(obs), torch::stack(goal), h0, torch::zeros({T, N}),
                                     policy_->has_bottleneck() ? torch::stack(eps) : torch::Tensor());
  const auto mask = torch::cat(alive);
  const auto count = mask.sum().clamp_min(1.0);
  const auto ret = torch::cat(returns);
  const auto log_prob = out.dist.LogProb(disc[0].defined() ? torch::cat(disc) : torch::Tensor(),
                                         cont[0].defined() ? torch::cat(cont) : torch::Tensor());
  const auto weight = options_.value_baseline ? (ret - out.value).detach() : ret;
  const auto policy_loss = -(weight * log_prob * mask).sum() / count;
  const auto value_loss = options_.value_baseline ? ((ret - out.value).pow(2) * mask).sum() / count
                                                  : torch::zeros({});
  const auto entropy = (out.dist.Entropy() * mask).sum() / count;
  const auto kl = (out.kl * mask).sum() / count;
  CheckFinite(policy_loss, "the policy loss");
  CheckFinite(value_loss, "the value loss");
  CheckFinite(kl, "the bottleneck KL");
  stats.seconds_forward += Since(t0);
  t0 = Clock::now();
  Step(policy_loss + common_.value_coef * value_loss - common_.entropy_coef * entropy + beta * kl);
  stats.seconds_backward += Since(t0);

  stats.policy_loss = policy_loss.item<double>();
  stats.value_loss = value_loss.item<double>();
  stats.entropy = entropy.item<double>();
  stats.kl = kl.item<double>();
  return Finish(stats);
}

INFOBOT_REGISTER_TRAINER(kReinforceTrainer, "reinforce", [](const AgentContext& c) -> std::unique_ptr<Agent> {
  Policy policy = MakePolicy(c.env, c.config, c.seed);
  return std::make_unique<Reinforce>(c.env, policy, ReinforceOptions::From(c.config.options, c.seed));
});

}  // namespace infobot::agents
