// agents/trainer.cpp — see trainer.h.
#include "agents/trainer.h"

#include <cmath>
#include <sstream>

#include "agents/flat_params.h"
#include "core/error.h"

namespace infobot::agents {

using scenarios::ScenarioInfo;

// ---------------------------------------------------------------------------------------------
// Trainer

Trainer::Trainer(scenarios::VectorEnv& env, Policy policy, const CommonOptions& common)
    : env_(env),
      io_(env),
      policy_(std::move(policy)),
      common_(common),
      gen_(at::make_generator<at::CPUGeneratorImpl>(common.seed)) {
  env_.Reset();
  obs_ = io_.Obs();
  goal_ = io_.Goal();
  if (policy_->recurrent()) hidden_ = torch::zeros({io_.rows(), policy_->hidden_size()});
  FlattenParameters();
}

void Trainer::FlattenParameters() {
  // A head may be added before the first update (AddHead); afterwards the sizes never change.
  int64_t total = 0;
  for (const auto& p : policy_->parameters()) total += p.numel();
  INFOBOT_CHECK(!flat_params_.defined() || flat_params_.numel() == total || updates_ == 0);
  FlattenModule(*policy_, &flat_params_, &flat_grads_);
}

void Trainer::SetGoalFilter(std::shared_ptr<GoalFilter> filter) {
  if (algorithm() != "a2c")
    throw ConfigError("/agent/comm/mode", "the listener gate is implemented for a2c only, this run uses " + algorithm());
  filter_ = std::move(filter);
  if (filter_) ConnectFilter(*filter_);
}

torch::Tensor Trainer::Filtered(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                                bool count) {
  if (!filter_) return goal;
  torch::NoGradGuard no_grad;
  filter_->SetStep(env_steps_);
  return filter_->Apply(*policy_, obs, goal, hidden, count);
}

void Trainer::SetGoalProvider(std::shared_ptr<ValueBufferGoal> provider) {
  INFOBOT_CHECK(updates_ == 0);
  if (provider && provider->state_dim() != policy_->shape().goal_dim)
    throw RuntimeError("internal error: the value-buffer goal has " + std::to_string(provider->state_dim()) +
                       " values, the policy's goal channel " + std::to_string(policy_->shape().goal_dim) +
                       " (build the policy with StateGoalShape)");
  goal_provider_ = std::move(provider);
  goal_ = CurrentGoal();
}

torch::Tensor Trainer::CurrentGoal() {
  if (!goal_provider_) return io_.Goal();
  return goal_provider_->goal().unsqueeze(0).expand({io_.rows(), -1}).contiguous();
}

torch::Tensor Trainer::CurrentFinalGoal() { return goal_provider_ ? CurrentGoal() : io_.FinalGoal(); }

void Trainer::BeginUpdate() {
  update_start_ = env_steps_;
  if (!goal_provider_) return;
  if (goal_provider_->Due(env_steps_)) {
    goal_provider_->Refresh([this](const torch::Tensor& states) {
      const auto g = goal_provider_->goal().unsqueeze(0).expand({states.size(0), -1});
      torch::Tensor hidden;
      if (policy_->recurrent()) hidden = torch::zeros({states.size(0), policy_->hidden_size()});
      std::vector<int64_t> sizes{states.size(0)};
      for (int d : io_.shape().obs_shape) sizes.push_back(d);
      // InferValue: the kernels' forward pass where the policy has one (a pass over the whole
      // buffer, every `refresh` steps, costs as much as thousands of training steps on LibTorch),
      // in chunks that keep the cnn body's scratch small.
      const auto all = states.view(sizes);
      std::vector<torch::Tensor> values;
      const int64_t chunk = 1024 - 1024 % io_.shape().agents;  // whole instances (the central critic)
      for (int64_t i = 0; i < all.size(0); i += chunk) {
        const int64_t n = std::min<int64_t>(chunk, all.size(0) - i);
        values.push_back(policy_->InferValue(all.narrow(0, i, n), g.narrow(0, i, n),
                                             hidden.defined() ? hidden.narrow(0, i, n) : hidden));
      }
      return torch::cat(values);
    }, env_steps_);
    goal_ = CurrentGoal();
  }
}

void Trainer::CheckFinite(const torch::Tensor& value, const char* term) const {
  if (!torch::isfinite(value).all().item<bool>()) {
    std::ostringstream s;
    s << algorithm() << ": " << term << " is not finite (NaN or Inf) at update " << updates_ + 1 << " (env step "
      << env_steps_ << "); training stopped before the optimiser step, the last checkpoint is intact."
      << " Lower the learning rate or check the rewards.";
    throw RuntimeError(s.str());
  }
}

void Trainer::Step(torch::Tensor loss) {
  CheckFinite(loss, "the total loss");
  optimizer_->zero_grad();
  loss.backward();
  const auto norm = torch::nn::utils::clip_grad_norm_(OptimizerParams(), common_.max_grad_norm);
  if (!std::isfinite(norm)) CheckFinite(torch::tensor(norm), "the gradient norm");
  optimizer_->step();
}

void Trainer::Sample(const PolicyOutput& out, torch::Tensor* discrete, torch::Tensor* continuous) {
  for (const auto& lp : out.dist.log_probs()) CheckFinite(lp, "the policy's action probabilities");
  out.dist.Sample(gen_, discrete, continuous);
  if (continuous->defined()) CheckFinite(*continuous, "the policy's continuous action");
}

void Trainer::SetExtension(std::shared_ptr<UpdateExtension> extension) {
  INFOBOT_CHECK(updates_ == 0);
  if (extension && algorithm() != "a2c")
    throw ConfigError("/agent/comm", "the communication losses are implemented for a2c only, this run uses " + algorithm());
  extension_ = std::move(extension);
  if (filter_) ConnectFilter(*filter_);
}

void Trainer::AddHead(const std::string& name, std::shared_ptr<torch::nn::Module> head) {
  INFOBOT_CHECK(updates_ == 0);
  policy_->register_module(name, std::move(head));
  heads_.push_back(name);
  // The head's parameters join the flat buffer; no step has been taken, so the optimiser has no
  // state yet and only needs to be pointed at the new buffer.
  FlattenParameters();
  for (auto& group : optimizer_->param_groups()) group.params() = OptimizerParams();
}

torch::Tensor Trainer::Noise(int64_t rows) {
  if (!policy_->has_bottleneck()) return torch::Tensor();
  return at::normal(0.0, 1.0, {rows, policy_->z_dim()}, gen_);
}

torch::Tensor Trainer::StepBonus(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& reward,
                                 const torch::Tensor& mask, int T, UpdateStats* stats) {
  Transition step;
  step.obs = obs, step.goal = goal, step.discrete = io_.DiscreteActions(), step.box = io_.ContinuousActions();
  step.next_obs = io_.NextObs(), step.done = io_.Done();
  step.rows = torch::arange(static_cast<int64_t>(io_.rows()), torch::kInt64);
  torch::Tensor live;  // the rows handed over: all, or those the mask keeps
  if (mask.defined()) {
    live = mask.nonzero().flatten();
    if (live.numel() == 0) return torch::zeros({io_.rows()});
    for (torch::Tensor* t : {&step.obs, &step.goal, &step.discrete, &step.box, &step.next_obs, &step.done, &step.rows})
      *t = t->index_select(0, live);
  }
  auto b = bonus_->Reward(step).to(torch::kFloat32).contiguous();
  INFOBOT_CHECK(b.dim() == 1 && b.size(0) == step.rows.size(0));
  CheckFinite(b.sum(), "the exploration bonus");
  stats->bonus += b.mean().item<double>() / T;
  bonus_abs_ += b.abs().sum().item<double>();
  reward_abs_ += (live.defined() ? reward.index_select(0, live) : reward).abs().sum().item<double>();
  if (!live.defined()) return b;
  return torch::zeros({io_.rows()}).index_copy_(0, live, b);
}

void Trainer::UpdateBonus(UpdateStats* stats) {
  if (!bonus_) return;
  bonus_->Update();
  const double total = bonus_abs_ + reward_abs_;
  stats->filter_stats.emplace_back("bonus_share", total > 0 ? bonus_abs_ / total : 0.0);
  for (auto& kv : bonus_->Stats()) stats->filter_stats.push_back(std::move(kv));
  bonus_abs_ = 0, reward_abs_ = 0;
}

UpdateStats Trainer::Finish(UpdateStats s) {
  if (goal_provider_)
    for (const auto& kv : goal_provider_->Stats(env_steps_)) s.filter_stats.push_back(kv);
  if (common_.beta_warmup > 0) s.filter_stats.emplace_back("beta", Beta());
  s.update = ++updates_;
  s.env_steps = env_steps_;
  s.episodes = episodes_;
  return s;
}

EvalResult Trainer::Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const {
  if (options.filter) {
    options.filter->SetStep(env_steps_);  // a scheduled gate as it is now
    ConnectFilter(*options.filter);       // with the extension's habit, if it learns one
  }
  if (!goal_provider_) return agents::Evaluate(policy_, scenario, options);
  EvalOptions o = options;
  o.goal = goal_provider_->goal();  // the current choice, frozen for the evaluation
  return agents::Evaluate(policy_, scenario, o);
}

}  // namespace infobot::agents
