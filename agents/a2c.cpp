// agents/a2c.cpp — see a2c.h. The whole algorithm is Update(): rollout, returns, one step.
#include "agents/a2c.h"

#include <chrono>

namespace infobot::agents {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

A2C::A2C(scenarios::VectorEnv& env, Policy policy, const A2COptions& options)
    : Trainer(env, std::move(policy), options.common), options_(options) {
  optimizer_ = std::make_unique<torch::optim::RMSprop>(
      OptimizerParams(),
      torch::optim::RMSpropOptions(options.common.lr).alpha(options.rms_alpha).eps(options.rms_eps));
}

UpdateStats A2C::Update() {
  using Clock = std::chrono::steady_clock;
  UpdateStats stats;
  BeginUpdate();
  const int T = options_.n_steps;
  const int64_t N = io_.rows();
  const double gamma = common_.gamma, beta = common_.beta;
  std::vector<torch::Tensor> obs, goal, eps, disc, cont, rewards, dones, starts, kls, labels;
  const torch::Tensor h0 = hidden_.defined() ? hidden_.clone() : torch::Tensor();
  torch::Tensor last_done = torch::zeros({N});

  // 1. Rollout: T steps of N rows with the current policy (no gradients).
  for (int t = 0; t < T; ++t) {
    auto t0 = Clock::now();
    torch::Tensor d, c, kl, next_hidden, goal_in;
    {
      torch::NoGradGuard no_grad;
      const auto e = Noise(N);
      goal_in = Filtered(obs_, goal_, hidden_);
      auto out = policy_->Infer(obs_, goal_in, hidden_, e, /*with_value=*/false);
      Sample(out, &d, &c);
      kl = out.kl;
      next_hidden = out.hidden;
      eps.push_back(e);
    }
    obs.push_back(obs_);
    goal.push_back(goal_in);
    if (predicts_goal()) labels.push_back(io_.Labels());  // the speakers' goals at t
    disc.push_back(d);
    cont.push_back(c);
    kls.push_back(kl);
    starts.push_back(t == 0 ? torch::zeros({N}) : last_done);
    stats.seconds_forward += Since(t0);

    t0 = Clock::now();
    io_.WriteActions(d, c);
    env_.Step();
    auto r = io_.Reward();
    const auto done = io_.Done();
    const auto truncated = io_.Truncated();
    io_.CollectEpisodes(&episode_log_, common_.episode_window, &episodes_);
    stats.seconds_env += Since(t0);

    t0 = Clock::now();
    if (bonus_) {
      const auto b = bonus_->Compute(obs_, goal_);
      stats.bonus += b.mean().item<double>() / T;
      r = r + b;
    }
    if (truncated.any().item<bool>()) {  // bootstrap a time-limit end from its final observation
      torch::NoGradGuard no_grad;
      const auto final_obs = io_.FinalObs();
      r = r + gamma * truncated *
                  policy_->InferValue(final_obs, Filtered(final_obs, CurrentFinalGoal(), hidden_, false), hidden_);
    }
    rewards.push_back(r - beta * kl);  // the modified reward r - beta * KL
    dones.push_back(done);
    last_done = done;
    if (next_hidden.defined()) hidden_ = next_hidden * (1.0 - done).unsqueeze(1);
    obs_ = io_.Obs();
    if (goal_provider_) goal_provider_->Add(obs_);
    goal_ = CurrentGoal();
    env_steps_ += env_.num_envs();
    stats.seconds_forward += Since(t0);
  }

  // 2. n-step returns, bootstrapped from the value of the next observation.
  auto t0 = Clock::now();
  torch::Tensor R;
  {
    torch::NoGradGuard no_grad;
    R = policy_->InferValue(obs_, Filtered(obs_, goal_, hidden_, false), hidden_);
  }
  std::vector<torch::Tensor> returns(T);
  for (int t = T - 1; t >= 0; --t) {
    R = rewards[t] + gamma * R * (1.0 - dones[t]);
    returns[t] = R;
  }

  // 3. One gradient step on the whole rollout (same bottleneck noise as the rollout).
  const auto obs_seq = torch::stack(obs), goal_seq = torch::stack(goal), starts_seq = torch::stack(starts);
  const auto eps_seq = policy_->has_bottleneck() ? torch::stack(eps) : torch::Tensor();
  auto out = policy_->Sequence(obs_seq, goal_seq, h0, starts_seq, eps_seq);
  torch::Tensor st_goal;  // the messages, straight-through: gradients reach the speakers of t - 1
  if (differentiable_ || predicts_goal()) {
    const auto probs = out.dist.log_probs()[utterance_component_].exp().view({T, N, -1});
    const auto said = torch::stack(disc).select(-1, utterance_component_);
    st_goal = StraightThrough(goal_seq, probs, said);
  }
  torch::Tensor prediction_loss;
  double prediction_accuracy = 0;
  if (predicts_goal()) {  // the listeners predict each speaker's goal from its message
    prediction_loss = GoalPredictionLoss(st_goal, torch::stack(labels), &prediction_accuracy);
    CheckFinite(prediction_loss, "the goal-prediction loss");
  }
  // The same forward pass again, on messages whose gradient reaches the speakers' utterance heads.
  if (differentiable_) out = policy_->Sequence(obs_seq, st_goal, h0, starts_seq, eps_seq);
  const auto flat_d = disc[0].defined() ? torch::cat(disc) : torch::Tensor();
  const auto flat_c = cont[0].defined() ? torch::cat(cont) : torch::Tensor();
  const auto log_prob = out.dist.LogProb(flat_d, flat_c);
  const auto advantages = torch::cat(returns) - out.value;
  const auto policy_loss = -(advantages.detach() * log_prob).mean();
  const auto value_loss = advantages.pow(2).mean();
  const auto entropy = out.dist.Entropy().mean();
  const auto kl = out.kl.mean();
  CheckFinite(policy_loss, "the policy loss");
  CheckFinite(value_loss, "the value loss");
  CheckFinite(kl, "the bottleneck KL");
  auto loss = policy_loss + common_.value_coef * value_loss - common_.entropy_coef * entropy + beta * kl;
  if (signal_coef_ > 0) {  // positive signalling: reward informative utterances
    const auto info = UtteranceInformation(out.dist);
    CheckFinite(info, "the utterance information");
    loss = loss - signal_coef_ * info;
    stats.filter_stats.emplace_back("utterance_info", info.item<double>());
  }
  if (prediction_loss.defined()) {
    loss = loss + predict_coef_ * prediction_loss;
    stats.filter_stats.emplace_back("goal_prediction", prediction_loss.item<double>());
    stats.filter_stats.emplace_back("goal_accuracy", prediction_accuracy);
  }
  stats.seconds_forward += Since(t0);
  t0 = Clock::now();
  Step(loss);
  stats.seconds_backward += Since(t0);

  stats.policy_loss = policy_loss.item<double>();
  stats.value_loss = value_loss.item<double>();
  stats.entropy = entropy.item<double>();
  stats.kl = kl.item<double>();
  if (filter_)
    for (auto& kv : filter_->TakeNamedStats()) stats.filter_stats.push_back(std::move(kv));
  return Finish(stats);
}

}  // namespace infobot::agents
