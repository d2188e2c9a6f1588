// agents/a2c.cpp — see a2c.h. The whole algorithm is Update(): rollout, returns, one step; the
// network's part of each goes through the backend (a2c_kernels.cpp or a2c_autograd.cpp).
#include "agents/a2c.h"

#include <algorithm>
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

A2C::~A2C() = default;

bool A2C::UsesKernels() const {
  if (backend_) return uses_kernels_;
  return policy_->kernels() && !policy_->recurrent() && !policy_->reads_instruction() && !filter_ && !extension_;
}

// The whole algorithm, rollout to optimiser step, reads top to bottom in one function (CleanRL's
// habit); the network's part of each step is the backend's.
UpdateStats A2C::Update() {
  using Clock = std::chrono::steady_clock;
  if (!backend_) {
    uses_kernels_ = UsesKernels();
    backend_ = uses_kernels_ ? MakeKernelBackend(*this) : MakeAutogradBackend(*this);
  }
  UpdateStats stats;
  BeginUpdate();
  const int T = options_.n_steps, N = io_.rows(), A = env_.info().num_agents();
  const float gamma = static_cast<float>(common_.gamma), beta = static_cast<float>(Beta());
  const size_t R = static_cast<size_t>(T) * N;
  rewards_.assign(R, 0.f);
  dones_.assign(R, 0.f);
  kl_.assign(R, 0.f);
  backend_->Begin(T);

  // 1. Rollout: T steps of N rows with the current policy.
  for (int t = 0; t < T; ++t) {
    auto t0 = Clock::now();
    torch::Tensor bonus_obs, bonus_goal;  // the observation the actions are taken from
    if (bonus_) {
      bonus_obs = io_.Obs();
      bonus_goal = CurrentGoal();
    }
    backend_->Act(t, kl_.data() + static_cast<size_t>(t) * N);
    stats.seconds_forward += Since(t0);

    t0 = Clock::now();
    env_.Step();
    io_.CollectEpisodes(&episode_log_, common_.episode_window, &episodes_);
    float* r = rewards_.data() + static_cast<size_t>(t) * N;
    float* done = dones_.data() + static_cast<size_t>(t) * N;
    std::copy(env_.reward(), env_.reward() + N, r);
    for (int i = 0; i < N; ++i) done[i] = env_.episode_done()[i / A] ? 1.f : 0.f;
    stats.seconds_env += Since(t0);

    t0 = Clock::now();
    if (bonus_) {
      const auto b = StepBonus(bonus_obs, bonus_goal, torch::from_blob(r, {N}).clone(), {}, T, &stats);
      for (int i = 0; i < N; ++i) r[i] += b.data_ptr<float>()[i];
    }
    bool time_limit = false;
    for (int e = 0; e < env_.num_envs(); ++e) time_limit = time_limit || env_.TimeLimitEnd(e);
    if (time_limit) backend_->Truncated(t);  // bootstrapped in step 2 from the final observation
    backend_->Advance(t, done);
    env_steps_ += env_.num_envs();
    stats.seconds_forward += Since(t0);
  }

  // 2. n-step returns, bootstrapped from the value of the next observation (and of the final
  //    observation where a time limit ended an episode), with the modified reward r - beta * KL.
  auto t0 = Clock::now();
  const float* next_value = backend_->Bootstrap(rewards_.data(), gamma);
  returns_.resize(R);
  for (int i = 0; i < N; ++i) {
    float ret = next_value[i];
    for (int t = T - 1; t >= 0; --t) {
      const size_t j = static_cast<size_t>(t) * N + i;
      ret = (rewards_[j] - beta * kl_[j]) + gamma * ret * (1.f - dones_[j]);
      returns_[j] = ret;
    }
  }
  UpdateBonus(&stats);  // a learned bonus trains on the rollout it saw
  stats.seconds_forward += Since(t0);

  // 3. One gradient step on the whole rollout: the loss's gradient, clipping, RMSProp.
  t0 = Clock::now();
  const kernels::Losses losses = backend_->Gradients(returns_.data(), &stats);
  ClipAndStep(losses);
  stats.seconds_backward += Since(t0);

  stats.policy_loss = losses.policy;
  stats.value_loss = losses.value;
  stats.entropy = losses.entropy;
  stats.kl = losses.kl;
  if (filter_)
    for (auto& kv : filter_->TakeNamedStats()) stats.filter_stats.push_back(std::move(kv));
  return Finish(stats);
}

void A2C::ClipAndStep(const kernels::Losses& losses) {
  auto check = [this](double x, const char* term) {
    if (!std::isfinite(x)) CheckFinite(torch::tensor(x), term);
  };
  check(losses.policy, "the policy loss");
  check(losses.value, "the value loss");
  check(losses.kl, "the bottleneck KL");
  check(losses.total, "the total loss");
  float* grads = flat_grads_.data_ptr<float>();
  const size_t P = static_cast<size_t>(flat_grads_.numel());
  const double norm = kernels::GradNorm(grads, P);
  check(norm, "the gradient norm");
  // The optimiser's own state, created as LibTorch's RMSprop creates it, so that checkpoints hold
  // it under LibTorch's key.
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
  kernels::ClipAndRmsProp(flat_params_.data_ptr<float>(), grads, st.square_avg().data_ptr<float>(), P, norm,
                          common_.max_grad_norm, ro.lr(), ro.alpha(), ro.eps());
}

INFOBOT_REGISTER_TRAINER(kA2CTrainer, "a2c", [](const AgentContext& c) -> std::unique_ptr<Agent> {
  Policy policy = MakePolicy(c.env, c.config, c.seed);
  return std::make_unique<A2C>(c.env, policy, A2COptions::From(c.config.options, c.seed));
});

}  // namespace infobot::agents
