// agents/a2c.cpp — see a2c.h. The whole algorithm is Update(): rollout, returns, one step.
#include "agents/a2c.h"

#include <ATen/CPUGeneratorImpl.h>

#include <chrono>
#include <cmath>

#include "agents/trainer_registry.h"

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

bool A2C::Fusable() const {
  return policy_->kernels() && policy_->options().body == "mlp" && !filter_ && !goal_provider_ && !extension_;
}

void A2C::Uniforms(float* out, int n) {
  auto* g = at::check_generator<at::CPUGeneratorImpl>(gen_);
  std::lock_guard<std::mutex> lock(gen_.mutex());
  for (int i = 0; i < n; ++i) out[i] = static_cast<float>(g->random() >> 8) * (1.f / 16777216.f);
}

void A2C::Normals(float* out, int n) {  // Marsaglia's polar method: two normals per accepted pair
  auto* g = at::check_generator<at::CPUGeneratorImpl>(gen_);
  std::lock_guard<std::mutex> lock(gen_.mutex());
  for (int i = 0; i < n; i += 2) {
    float u, v, s;
    do {
      u = static_cast<float>(g->random() >> 8) * (2.f / 16777216.f) - 1.f;
      v = static_cast<float>(g->random() >> 8) * (2.f / 16777216.f) - 1.f;
      s = u * u + v * v;
    } while (s >= 1.f || s == 0.f);
    const float f = std::sqrt(-2.f * std::log(s) / s);
    out[i] = u * f;
    if (i + 1 < n) out[i + 1] = v * f;
  }
}

// Longer than about 80 lines on purpose: the whole algorithm, rollout to optimiser step, reads top
// to bottom in one function (CleanRL's habit).
UpdateStats A2C::FusedUpdate() {
  using Clock = std::chrono::steady_clock;
  UpdateStats stats;
  const int T = options_.n_steps, N = io_.rows(), A = env_.info().num_agents();
  const double gamma = common_.gamma, beta = common_.beta;
  fused::Net net;
  INFOBOT_CHECK(policy_->FusedLayout(&net));
  const int D = net.D, G = net.G, Z = net.Z, K = static_cast<int>(net.nvec.size()), B = net.mean.out;
  const auto& box = env_.info().agents[0].continuous_actions;
  const bool clamp = B > 0 && std::isfinite(box.low()) && std::isfinite(box.high());
  fused_.Begin(net, T, N);
  eps_.resize(static_cast<size_t>(N) * Z);
  uniforms_.resize(static_cast<size_t>(N) * K);
  gauss_.resize(static_cast<size_t>(N) * B);
  rewards_.assign(static_cast<size_t>(T) * N, 0.f);
  dones_.assign(static_cast<size_t>(T) * N, 0.f);
  kl_.resize(static_cast<size_t>(T) * N);
  std::vector<std::pair<int, int>> truncated;  // (rollout row of the instance's first agent, first extra row)
  const auto obs0 = obs_.reshape({N, -1}).to(torch::kFloat32).contiguous();
  const auto goal0 = goal_.to(torch::kFloat32).contiguous();
  const float* obs = obs0.data_ptr<float>();
  const float* goal = G > 0 ? goal0.data_ptr<float>() : nullptr;

  // 1. Rollout: T steps of N rows with the current policy; the workspace keeps the activations.
  for (int t = 0; t < T; ++t) {
    auto t0 = Clock::now();
    Normals(eps_.data(), N * Z);
    Uniforms(uniforms_.data(), N * K);
    Normals(gauss_.data(), N * B);
    float* cont = B > 0 ? env_.continuous_actions() : nullptr;
    if (!fused_.Act(net, t, obs, goal, eps_.data(), uniforms_.data(), gauss_.data(), env_.discrete_actions(), cont,
                    kl_.data() + static_cast<size_t>(t) * N))
      CheckFinite(torch::tensor(NAN), "the policy's action probabilities");
    if (clamp)
      for (int i = 0; i < N * B; ++i) cont[i] = std::clamp(cont[i], box.low(), box.high());
    torch::Tensor bonus_obs, bonus_goal;  // the observation the actions were taken from
    if (bonus_) {
      std::vector<int64_t> sizes{N};
      for (int d : io_.shape().obs_shape) sizes.push_back(d);
      bonus_obs = torch::from_blob(const_cast<float*>(obs), {N, D}).clone().view(sizes);
      bonus_goal = G > 0 ? torch::from_blob(const_cast<float*>(goal), {N, G}).clone() : torch::zeros({N, 0});
    }
    stats.seconds_forward += Since(t0);

    t0 = Clock::now();
    env_.Step();
    io_.CollectEpisodes(&episode_log_, common_.episode_window, &episodes_);
    float* r = rewards_.data() + static_cast<size_t>(t) * N;
    float* done = dones_.data() + static_cast<size_t>(t) * N;
    std::copy(env_.reward(), env_.reward() + N, r);
    for (int i = 0; i < N; ++i) done[i] = env_.episode_done()[i / A] ? 1.f : 0.f;
    for (int e = 0; e < env_.num_envs(); ++e)  // bootstrapped in step 2 from the final observation
      if (env_.truncated()[e])
        truncated.emplace_back(t * N + e * A, fused_.AddExtra(net, env_.final_obs() + static_cast<size_t>(e) * A * D,
                                                              G > 0 ? env_.final_goal() + static_cast<size_t>(e) * A * G
                                                                    : nullptr,
                                                              A));
    stats.seconds_env += Since(t0);

    t0 = Clock::now();
    if (bonus_) {
      const auto b = bonus_->Reward(bonus_obs, bonus_goal).contiguous();
      stats.bonus += b.mean().item<double>() / T;
      for (int i = 0; i < N; ++i) r[i] += b.data_ptr<float>()[i];
    }
    obs = env_.obs();
    goal = G > 0 ? env_.goal() : nullptr;
    env_steps_ += env_.num_envs();
    stats.seconds_forward += Since(t0);
  }

  // 2. n-step returns, bootstrapped from the value of the next observation (and of the final
  //    observation where a time limit ended an episode), with the modified reward r - beta * KL.
  auto t0 = Clock::now();
  const float* V = fused_.Values(net, obs, goal);
  const size_t R = static_cast<size_t>(T) * N;
  for (const auto& [row, extra] : truncated)
    for (int k = 0; k < A; ++k) rewards_[row + k] += static_cast<float>(gamma) * V[R + N + extra + k];
  returns_.resize(R);
  for (int i = 0; i < N; ++i) {
    float ret = V[R + i];
    for (int t = T - 1; t >= 0; --t) {
      const size_t j = static_cast<size_t>(t) * N + i;
      ret = (rewards_[j] - static_cast<float>(beta) * kl_[j]) + static_cast<float>(gamma) * ret * (1.f - dones_[j]);
      returns_[j] = ret;
    }
  }
  stats.seconds_forward += Since(t0);

  // 3. One gradient step: the loss's gradient by hand, then clipping and RMSProp as in Step().
  t0 = Clock::now();
  float* grads = flat_grads_.data_ptr<float>();
  const size_t P = static_cast<size_t>(flat_grads_.numel());
  std::fill(grads, grads + P, 0.f);
  const auto losses = fused_.Backward(net, returns_.data(), {common_.value_coef, common_.entropy_coef, beta});
  auto check = [this](double x, const char* term) {
    if (!std::isfinite(x)) CheckFinite(torch::tensor(x), term);
  };
  check(losses.policy, "the policy loss");
  check(losses.value, "the value loss");
  check(losses.kl, "the bottleneck KL");
  check(losses.total, "the total loss");
  const double norm = fused::GradNorm(grads, P);
  check(norm, "the gradient norm");
  // The optimiser's own state (created as LibTorch's RMSprop creates it), so checkpoints and the
  // LibTorch path see the same optimiser.
  auto& group = optimizer_->param_groups().at(0);
  const auto& ro = static_cast<const torch::optim::RMSpropOptions&>(group.options());
  INFOBOT_CHECK(ro.momentum() == 0 && !ro.centered() && ro.weight_decay() == 0);
  auto& state = optimizer_->state();
  const auto key = c10::guts::to_string(flat_params_.unsafeGetTensorImpl());
  if (state.find(key) == state.end()) {
    auto st = std::make_unique<torch::optim::RMSpropParamState>();
    st->step(0);
    st->square_avg(torch::zeros_like(flat_params_, torch::MemoryFormat::Preserve));
    state[key] = std::move(st);
  }
  auto& st = static_cast<torch::optim::RMSpropParamState&>(*state[key]);
  st.step(st.step() + 1);
  fused::ClipAndRmsProp(flat_params_.data_ptr<float>(), grads, st.square_avg().data_ptr<float>(), P, norm,
                        common_.max_grad_norm, ro.lr(), ro.alpha(), ro.eps());
  stats.seconds_backward += Since(t0);

  obs_ = io_.Obs();
  goal_ = io_.Goal();
  stats.policy_loss = losses.policy;
  stats.value_loss = losses.value;
  stats.entropy = losses.entropy;
  stats.kl = losses.kl;
  return Finish(stats);
}

// Longer than about 80 lines on purpose: the whole algorithm, rollout to optimiser step, reads top
// to bottom in one function (CleanRL's habit).
UpdateStats A2C::Update() {
  using Clock = std::chrono::steady_clock;
  if (Fusable()) return FusedUpdate();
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
    if (extension_ && extension_->NeedsLabels()) labels.push_back(io_.Labels());  // e.g. the speakers' goals at t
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
      const auto b = bonus_->Reward(obs_, goal_);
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
  if (extension_)  // e.g. comm/'s losses, which may run the pass again on straight-through messages
    extension_->Prepare(*policy_, Rollout{obs_seq, goal_seq, starts_seq, eps_seq, h0, torch::stack(disc),
                                          labels.empty() ? torch::Tensor() : torch::stack(labels)},
                        &out);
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
  if (extension_) {
    for (const auto& term : extension_->Terms(out)) {
      CheckFinite(term.value, term.what.c_str());
      loss = loss + term.coef * term.value;
      if (!term.stat.empty()) stats.filter_stats.emplace_back(term.stat, term.value.item<double>());
    }
    for (auto& kv : extension_->Stats()) stats.filter_stats.push_back(std::move(kv));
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

INFOBOT_REGISTER_TRAINER(kA2CTrainer, "a2c", [](const AgentContext& c) -> std::unique_ptr<Agent> {
  Policy policy = MakePolicy(c.env, c.config, c.seed);
  return std::make_unique<A2C>(c.env, policy, A2COptions::From(c.config.options, c.seed));
});

}  // namespace infobot::agents
