// agents/sac.cpp — see sac.h. The whole algorithm: Update() (act, store, learn) and
// GradientStep() (critic, actor, temperature, targets).
#include "agents/sac.h"

#include <chrono>
#include <cmath>
#include <sstream>

#include "agents/flat_params.h"
#include "agents/trainer_registry.h"
#include "core/error.h"

namespace infobot::agents {

namespace {
double Since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const scenarios::AgentSpec& OnlyBox(const scenarios::VectorEnv& env) {
  const auto& a = env.info().agents[0];
  const auto& box = a.continuous_actions;
  if (a.discrete_actions.size() > 0 || box.size() == 0 || !std::isfinite(box.low()) || !std::isfinite(box.high()))
    throw ConfigError("/agent/algorithm", "sac needs a continuous action space with finite bounds and no discrete part; " +
                                              env.info().name + " has " + a.discrete_actions.ToString() + " + " +
                                              box.ToString());
  return a;
}
}  // namespace

SAC::SAC(scenarios::VectorEnv& env, const NetworkOptions& network, const SACOptions& options, bool state_goal)
    : env_(env),
      io_(env),
      network_(network),
      options_(options),
      D_(StateGoalShape(io_.shape()).goal_dim),  // the flat observation's size
      G_(state_goal ? D_ : io_.shape().goal_dim),
      A_(OnlyBox(env).continuous_actions.size()),
      low_(env.info().agents[0].continuous_actions.low()),
      high_(env.info().agents[0].continuous_actions.high()),
      replay_(std::max<int64_t>(1, options.buffer_size), D_, G_, A_),
      gen_(at::make_generator<at::CPUGeneratorImpl>(options.seed)) {
  if (network.body != "mlp") throw ConfigError("/agent/network/body", "sac implements the mlp body only");
  torch::manual_seed(options.seed);
  actor_ = SACActor(D_, G_, A_, low_, high_, network);
  critic_ = TwinQ(D_ + G_ + A_, network.critic_hidden);
  target_ = TwinQ(D_ + G_ + A_, network.critic_hidden);
  FlattenModule(*actor_, &actor_params_, &actor_grads_);
  FlattenModule(*critic_, &critic_params_, &critic_grads_);
  FlattenModule(*target_, &target_params_, &target_grads_);
  {
    torch::NoGradGuard no_grad;
    target_params_.copy_(critic_params_);
  }
  for (auto& p : target_->parameters()) p.requires_grad_(false);  // only ever read, under InferenceMode
  log_alpha_ = torch::zeros({1}, torch::requires_grad(true));  // alpha = 1 (Stable-Baselines3's "auto")
  alpha_ = options.autotune ? 1.0 : options.alpha;
  target_entropy_ = -static_cast<double>(A_);
  const auto adam = torch::optim::AdamOptions(options.lr);
  actor_opt_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{actor_params_}, adam);
  critic_opt_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{critic_params_},
                                                     torch::optim::AdamOptions(options.q_lr));
  alpha_opt_ = std::make_unique<torch::optim::Adam>(std::vector<torch::Tensor>{log_alpha_}, adam);
  env_.Reset();
  obs_ = io_.Obs().reshape({io_.rows(), D_});
  goal_ = CurrentGoal();
}

void SAC::SetGoalProvider(std::shared_ptr<ValueBufferGoal> provider) {
  INFOBOT_CHECK(updates_ == 0 && provider);
  if (provider->state_dim() != G_)
    throw RuntimeError("internal error: the value-buffer goal has " + std::to_string(provider->state_dim()) +
                       " values, sac's goal channel " + std::to_string(G_));
  goal_provider_ = std::move(provider);
  goal_ = CurrentGoal();
}

torch::Tensor SAC::CurrentGoal() const {
  if (goal_provider_) return goal_provider_->goal().unsqueeze(0).expand({io_.rows(), -1}).contiguous();
  if (G_ == 0) return torch::zeros({io_.rows(), 0});
  return io_.Goal();
}

void SAC::RefreshGoal() {
  goal_provider_->Refresh([this](const torch::Tensor& states) {
    const auto g = goal_provider_->goal().unsqueeze(0).expand({states.size(0), -1});
    const auto a = actor_->forward(states, g, torch::Tensor(), torch::Tensor()).action;
    return std::get<0>(critic_->forward(Input(states, g, a)).min(0));
  }, env_steps_);
  goal_ = CurrentGoal();
}

torch::Tensor SAC::Input(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& action) const {
  return G_ > 0 ? torch::cat({obs, goal, action}, 1) : torch::cat({obs, action}, 1);
}

torch::Tensor SAC::NoiseZ(int64_t rows) {
  if (!actor_->has_bottleneck()) return torch::Tensor();
  return at::normal(0.0, 1.0, {rows, actor_->z_dim()}, gen_);
}

torch::Tensor SAC::RandomActions(int64_t rows) {
  return at::rand({rows, A_}, gen_) * (high_ - low_) + low_;  // uniform over the box (Space::Sample's rule)
}

UpdateStats SAC::Update() {
  using Clock = std::chrono::steady_clock;
  UpdateStats stats;
  auto t0 = Clock::now();
  if (goal_provider_ && goal_provider_->Due(env_steps_)) RefreshGoal();
  const int64_t N = io_.rows();
  INFOBOT_CHECK(goal_.size(1) == G_);  // a state goal (state_goal) needs SetGoalProvider first
  torch::Tensor action;
  if (env_steps_ < options_.learning_starts) {
    action = RandomActions(N);
  } else {
    torch::NoGradGuard no_grad;
    const auto eps_z = NoiseZ(N);
    action = actor_->forward(obs_, goal_, eps_z, at::normal(0.0, 1.0, {N, A_}, gen_)).action;
  }
  stats.seconds_forward += Since(t0);

  t0 = Clock::now();
  io_.WriteActions(torch::Tensor(), action);
  env_.Step();
  const auto done = io_.Done();
  const auto next_obs =
      torch::where(done.unsqueeze(1) > 0, io_.FinalObs().reshape({N, D_}), io_.Obs().reshape({N, D_}));
  replay_.Add(obs_, goal_, action, io_.Reward(), next_obs, io_.Terminated(), io_.Truncated());
  io_.CollectEpisodes(&episode_log_, options_.episode_window, &episodes_);
  obs_ = io_.Obs().reshape({N, D_});
  if (goal_provider_) goal_provider_->Add(obs_, env_steps_);
  env_steps_ += env_.num_envs();
  goal_ = CurrentGoal();  // the scenario's goal for the new observations, or the provider's
  stats.seconds_env += Since(t0);

  if (env_steps_ >= options_.learning_starts && env_steps_ >= learning_resumes_) {
    owed_ += options_.updates_per_step * static_cast<double>(env_.num_envs());
    int taken = 0, actor_rounds = 0;
    for (; owed_ >= 1.0; owed_ -= 1.0, ++taken) actor_rounds += GradientStep(&stats);
    // Means over this update's critic steps and actor steps (an update without an actor step
    // reports the previous one's actor statistics).
    if (taken > 0) stats.value_loss /= taken;
    if (actor_rounds > 0) {
      stats.policy_loss /= actor_rounds, stats.entropy /= actor_rounds, stats.kl /= actor_rounds;
      last_actor_ = {stats.policy_loss, stats.entropy, stats.kl};
    } else {
      stats.policy_loss = last_actor_[0], stats.entropy = last_actor_[1], stats.kl = last_actor_[2];
    }
  }
  stats.filter_stats.emplace_back("alpha", alpha_);
  if (options_.beta_warmup > 0) stats.filter_stats.emplace_back("beta", Beta());
  if (goal_provider_)
    for (const auto& kv : goal_provider_->Stats(env_steps_)) stats.filter_stats.push_back(kv);
  stats.update = ++updates_;
  stats.env_steps = env_steps_;
  stats.episodes = episodes_;
  return stats;
}

torch::Tensor SAC::CriticTarget(const ReplayBatch& b, const torch::Tensor& eps_z, const torch::Tensor& eps_a) {
  c10::InferenceMode inference;  // cheaper than NoGradGuard: no version counters, no views tracked
  const auto next = actor_->forward(b.next_obs, b.goal, eps_z, eps_a);
  const auto next_q = std::get<0>(target_->forward(Input(b.next_obs, b.goal, next.action)).min(0));
  auto reward = b.reward;
  if (actor_->has_bottleneck() && options_.beta > 0) reward = reward - Beta() * actor_->KL(b.obs, b.goal);
  return reward + options_.gamma * (1.0 - b.terminated) * (next_q - alpha_ * next.log_prob);
}

torch::Tensor SAC::CriticLoss(const ReplayBatch& b, const torch::Tensor& y) {
  const auto q = critic_->forward(Input(b.obs, b.goal, b.action));  // [2, B]
  return (q - y.unsqueeze(0)).pow(2).mean(1).sum();
}

torch::Tensor SAC::ActorLoss(const ReplayBatch& b, const torch::Tensor& eps_z, const torch::Tensor& eps_a,
                             torch::Tensor* log_prob, torch::Tensor* kl) {
  const auto pi = actor_->forward(b.obs, b.goal, eps_z, eps_a);
  const auto q = std::get<0>(critic_->forward(Input(b.obs, b.goal, pi.action), /*frozen_weights=*/true).min(0));
  *log_prob = pi.log_prob;
  *kl = pi.kl;
  auto loss = (alpha_ * pi.log_prob - q).mean();
  if (actor_->has_bottleneck() && options_.beta > 0) loss = loss + Beta() * pi.kl.mean();
  return loss;
}

torch::Tensor SAC::AlphaLoss(const torch::Tensor& log_prob) const {
  return -(log_alpha_ * (log_prob.detach() + target_entropy_)).mean();
}

void SAC::OptimiserStep(torch::optim::Optimizer& opt, const torch::Tensor& loss, const char* term) {
  if (!torch::isfinite(loss).all().item<bool>()) {
    std::ostringstream s;
    s << "sac: " << term << " is not finite (NaN or Inf) at gradient step " << gradient_steps_ + 1 << " (env step "
      << env_steps_ << "); training stopped before the optimiser step, the last checkpoint is intact."
      << " Lower the learning rate or check the rewards.";
    throw RuntimeError(s.str());
  }
  opt.zero_grad();
  loss.backward();
  opt.step();
}

int SAC::GradientStep(UpdateStats* stats) {
  using Clock = std::chrono::steady_clock;
  auto t0 = Clock::now();
  const int64_t B = options_.batch_size;
  const ReplayBatch b = replay_.Sample(B, gen_);
  const auto y = CriticTarget(b, NoiseZ(B), at::normal(0.0, 1.0, {B, A_}, gen_));
  const auto critic_loss = CriticLoss(b, y);
  stats->seconds_forward += Since(t0);
  t0 = Clock::now();
  OptimiserStep(*critic_opt_, critic_loss, "the critic loss");
  stats->value_loss += critic_loss.item<double>();
  ++gradient_steps_;
  stats->seconds_backward += Since(t0);

  int actor_steps = 0;
  if (gradient_steps_ % options_.policy_frequency == 0) {
    for (int k = 0; k < options_.policy_frequency; ++k, ++actor_steps) {  // CleanRL: delayed, then as many actor steps
      t0 = Clock::now();
      torch::Tensor log_prob, kl;
      const auto actor_loss = ActorLoss(b, NoiseZ(B), at::normal(0.0, 1.0, {B, A_}, gen_), &log_prob, &kl);
      stats->seconds_forward += Since(t0);
      t0 = Clock::now();
      OptimiserStep(*actor_opt_, actor_loss, "the actor loss");
      if (options_.autotune) {
        OptimiserStep(*alpha_opt_, AlphaLoss(log_prob), "the temperature loss");
        alpha_ = std::exp(log_alpha_.item<double>());
      }
      stats->seconds_backward += Since(t0);
      stats->policy_loss += actor_loss.item<double>();
      stats->entropy += -log_prob.mean().item<double>();
      stats->kl += kl.mean().item<double>();
    }
  }
  if (gradient_steps_ % options_.target_frequency == 0) {
    torch::NoGradGuard no_grad;
    target_params_.mul_(1.0 - options_.tau).add_(critic_params_, options_.tau);
  }
  return actor_steps;
}

INFOBOT_REGISTER_TRAINER(kSACTrainer, "sac", [](const AgentContext& c) -> std::unique_ptr<Agent> {
  return std::make_unique<SAC>(c.env, c.config.network, SACOptions::From(c.config.options, c.seed),
                               c.config.goal.enabled());
});

}  // namespace infobot::agents
