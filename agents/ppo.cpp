// agents/ppo.cpp — see ppo.h. The whole algorithm is Update(): rollout, GAE, epochs.
#include "agents/ppo.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "agents/checkpoint.h"
#include "agents/trainer_registry.h"
#include "core/error.h"

namespace infobot::agents {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

PPO::PPO(scenarios::VectorEnv& env, Policy policy, const PPOOptions& options)
    : Trainer(env, std::move(policy), options.common), options_(options) {
  optimizer_ = std::make_unique<torch::optim::Adam>(OptimizerParams(),
                                                    torch::optim::AdamOptions(options.common.lr).eps(options.adam_eps));
  const int64_t samples = static_cast<int64_t>(options.n_steps) * io_.rows();
  const int64_t units = policy_->recurrent() ? io_.rows() : samples;
  if (options.minibatches > units)
    throw ConfigError("/agent/minibatches", "is " + std::to_string(options.minibatches) + " but a rollout has only " +
                                                std::to_string(units) +
                                                (policy_->recurrent() ? " env rows (recurrent minibatches are rows)"
                                                                      : " samples"));
  if (options.normalize_obs) {
    policy_->EnableObsNorm();
    obs_ = Observe(io_.Obs());
  }
  if (options.normalize_reward) {
    return_stats_ = RunningNorm(std::vector<int64_t>{});
    returns_ = torch::zeros({io_.rows()});
  }
}

torch::Tensor PPO::Observe(const torch::Tensor& raw) {
  if (!policy_->obs_norm()) return raw;
  policy_->obs_norm_stats()->Update(raw);
  return policy_->Normalise(raw);
}

torch::Tensor PPO::ScaleReward(const torch::Tensor& r, const torch::Tensor& done) {
  if (!options_.normalize_reward) return r;
  returns_ = returns_ * common_.gamma + r;
  return_stats_->Update(returns_);
  returns_ = returns_ * (1.0 - done);  // a new episode starts its return afresh
  return return_stats_->Scale(r);
}

void PPO::SaveAlgorithmState(torch::serialize::OutputArchive& archive) const {
  torch::serialize::OutputArchive stats;
  return_stats_->save(stats);
  archive.write("return_stats", stats);
  archive.write("returns", returns_);
}

void PPO::LoadAlgorithmState(torch::serialize::InputArchive& archive, const std::string& file) {
  LoadModule(archive, "return_stats", *return_stats_, file);
  const double count = return_stats_->count(), var = return_stats_->var().item<double>();
  if (!(count > 0 && var >= 0 && std::isfinite(count) && std::isfinite(var)))  // NaN fails too
    throw RuntimeError(file + " holds a reward scaler with a negative count or variance");
  returns_ = ReadLike(archive, "returns", returns_, file);
}

// Longer than about 80 lines on purpose: the whole algorithm, rollout to optimiser step, reads top
// to bottom in one function (CleanRL's habit).
UpdateStats PPO::Update() {
  using Clock = std::chrono::steady_clock;
  UpdateStats stats;
  BeginUpdate();
  if (options_.lr_anneal_steps > 0) {
    const double frac = std::max(0.0, 1.0 - static_cast<double>(env_steps_) / static_cast<double>(options_.lr_anneal_steps));
    for (auto& group : optimizer_->param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(common_.lr * frac);
  }
  const int T = options_.n_steps;
  const int64_t N = io_.rows();
  const double gamma = common_.gamma, lambda = options_.gae_lambda, beta = Beta();
  std::vector<torch::Tensor> obs, goal, eps, disc, cont, rewards, dones, starts, values, logps;
  const torch::Tensor h0 = hidden_.defined() ? hidden_.clone() : torch::Tensor();
  torch::Tensor last_done = torch::zeros({N});

  // 1. Rollout with the current policy, keeping log-probabilities and values.
  for (int t = 0; t < T; ++t) {
    auto t0 = Clock::now();
    torch::Tensor d, c, kl, next_hidden;
    {
      torch::NoGradGuard no_grad;
      const auto e = Noise(N);
      auto out = policy_->Infer(obs_, goal_, hidden_, e);
      Sample(out, &d, &c);
      logps.push_back(out.dist.LogProb(d, c));
      values.push_back(out.value);
      kl = out.kl;
      next_hidden = out.hidden;
      eps.push_back(e);
    }
    obs.push_back(obs_);
    goal.push_back(goal_);
    disc.push_back(d);
    cont.push_back(c);
    starts.push_back(t == 0 ? torch::zeros({N}) : last_done);
    stats.seconds_forward += Since(t0);

    t0 = Clock::now();
    io_.WriteActions(d, c);
    env_.Step();
    const auto done = io_.Done();
    auto r = ScaleReward(io_.Reward(), done);
    const auto truncated = io_.TimeLimitEnd();  // bootstrapped: ended by the time limit alone
    io_.CollectEpisodes(&episode_log_, common_.episode_window, &episodes_);
    stats.seconds_env += Since(t0);

    t0 = Clock::now();
    if (bonus_) r = r + StepBonus(obs_, goal_, r, {}, T, &stats);
    if (truncated.any().item<bool>()) {
      torch::NoGradGuard no_grad;
      r = r + gamma * truncated * policy_->InferValue(policy_->Normalise(io_.FinalObs()), CurrentFinalGoal(), hidden_);
    }
    rewards.push_back(r - beta * kl);
    dones.push_back(done);
    last_done = done;
    if (next_hidden.defined()) hidden_ = next_hidden * (1.0 - done).unsqueeze(1);
    obs_ = Observe(io_.Obs());
    if (goal_provider_) goal_provider_->Add(obs_, env_steps_);
    goal_ = CurrentGoal();
    env_steps_ += env_.num_envs();
    stats.seconds_forward += Since(t0);
  }

  UpdateBonus(&stats);  // a learned bonus trains on the rollout it saw

  // 2. Generalised advantage estimation.
  auto t0 = Clock::now();
  torch::Tensor next_value;
  {
    torch::NoGradGuard no_grad;
    next_value = policy_->InferValue(obs_, goal_, hidden_);
  }
  std::vector<torch::Tensor> adv(T);
  torch::Tensor gae = torch::zeros({N});
  for (int t = T - 1; t >= 0; --t) {
    const auto nv = t == T - 1 ? next_value : values[t + 1];
    const auto delta = rewards[t] + gamma * nv * (1.0 - dones[t]) - values[t];
    gae = delta + gamma * lambda * (1.0 - dones[t]) * gae;
    adv[t] = gae;
  }
  const auto A = torch::stack(adv);                       // [T, N]
  const auto Ret = A + torch::stack(values);              // [T, N]
  const auto OldLogp = torch::stack(logps);               // [T, N]
  const auto OldV = torch::stack(values);                 // [T, N]
  const auto Obs = torch::stack(obs), Goal = torch::stack(goal), Starts = torch::stack(starts);
  const auto Eps = policy_->has_bottleneck() ? torch::stack(eps) : torch::Tensor();
  const auto Disc = disc[0].defined() ? torch::stack(disc) : torch::Tensor();  // [T, N, K]
  const auto Cont = cont[0].defined() ? torch::stack(cont) : torch::Tensor();
  stats.seconds_forward += Since(t0);

  // 3. Epochs of clipped-surrogate minibatch updates.
  const bool rec = policy_->recurrent();
  const int64_t units = rec ? N : static_cast<int64_t>(T) * N;
  const int64_t mb = options_.minibatches;
  double pl_sum = 0, vl_sum = 0, ent_sum = 0, kl_sum = 0;
  int steps = 0;
  for (int epoch = 0; epoch < options_.epochs; ++epoch) {
    const auto perm = torch::randperm(units, gen_, torch::kLong);
    for (int64_t m = 0; m < mb; ++m) {
      t0 = Clock::now();
      const auto idx = perm.slice(0, m * units / mb, (m + 1) * units / mb);
      PolicyOutput out = [&] {
        if (rec)  // whole sequences of the chosen rows
          return policy_->Sequence(Obs.index_select(1, idx), Goal.index_select(1, idx), h0.index_select(0, idx),
                                   Starts.index_select(1, idx), Eps.defined() ? Eps.index_select(1, idx) : Eps);
        auto sel = [&](const torch::Tensor& x) { return x.defined() ? x.flatten(0, 1).index_select(0, idx) : x; };
        return policy_->forward(sel(Obs), sel(Goal), torch::Tensor(), sel(Eps));
      }();
      auto pick = [&](const torch::Tensor& x) {
        if (!x.defined()) return x;
        return rec ? x.index_select(1, idx).flatten(0, 1) : x.flatten(0, 1).index_select(0, idx);
      };
      const auto logp = out.dist.LogProb(pick(Disc), pick(Cont));
      auto a = pick(A);
      a = (a - a.mean()) / (a.std() + 1e-8);
      const auto ratio = torch::exp(logp - pick(OldLogp));
      const auto policy_loss =
          -torch::min(ratio * a, torch::clamp(ratio, 1.0 - options_.clip, 1.0 + options_.clip) * a).mean();
      const auto ret = pick(Ret);
      auto value_loss = 0.5 * (out.value - ret).pow(2).mean();
      if (options_.clip_value) {
        const auto old_v = pick(OldV);
        const auto clipped = old_v + torch::clamp(out.value - old_v, -options_.clip, options_.clip);
        value_loss = 0.5 * torch::max((out.value - ret).pow(2), (clipped - ret).pow(2)).mean();
      }
      const auto entropy = out.dist.Entropy().mean();
      const auto kl = out.kl.mean();
      CheckFinite(policy_loss, "the policy loss");
      CheckFinite(value_loss, "the value loss");
      CheckFinite(kl, "the bottleneck KL");
      stats.seconds_forward += Since(t0);
      t0 = Clock::now();
      Step(policy_loss + common_.value_coef * value_loss - common_.entropy_coef * entropy + Beta() * kl);
      stats.seconds_backward += Since(t0);
      pl_sum += policy_loss.item<double>();
      vl_sum += value_loss.item<double>();
      ent_sum += entropy.item<double>();
      kl_sum += kl.item<double>();
      ++steps;
    }
  }
  stats.policy_loss = pl_sum / steps;
  stats.value_loss = vl_sum / steps;
  stats.entropy = ent_sum / steps;
  stats.kl = kl_sum / steps;
  return Finish(stats);
}

INFOBOT_REGISTER_TRAINER(kPPOTrainer, "ppo", [](const AgentContext& c) -> std::unique_ptr<Agent> {
  Policy policy = MakePolicy(c.env, c.config, c.seed);
  return std::make_unique<PPO>(c.env, policy, PPOOptions::From(c.config.options, c.seed));
});

}  // namespace infobot::agents
