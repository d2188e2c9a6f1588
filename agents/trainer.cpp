// agents/trainer.cpp — see trainer.h.
#include "agents/trainer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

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
  torch::NoGradGuard no_grad;
  auto params = policy_->parameters();
  int64_t total = 0;
  for (const auto& p : params) total += p.numel();
  if (!flat_params_.defined() || (flat_params_.numel() != total && updates_ == 0)) {  // new, or a head added
    flat_params_ = torch::empty({total});
    flat_grads_ = torch::zeros({total});
  }
  INFOBOT_CHECK(flat_params_.numel() == total);
  int64_t off = 0;
  for (auto& p : params) {
    const int64_t n = p.numel();
    auto slice = flat_params_.narrow(0, off, n);
    slice.copy_(p.detach().reshape({-1}));
    p.set_data(slice.view(p.sizes()));
    p.mutable_grad() = flat_grads_.narrow(0, off, n).view(p.sizes());
    off += n;
  }
  flat_params_.mutable_grad() = flat_grads_;
}

void Trainer::SetGoalFilter(std::shared_ptr<GoalFilter> filter) {
  if (algorithm() != "a2c")
    throw ConfigError("/agent/comm/mode", "the listener gate is implemented for a2c only, this run uses " + algorithm());
  filter_ = std::move(filter);
}

torch::Tensor Trainer::Filtered(const torch::Tensor& obs, const torch::Tensor& goal, const torch::Tensor& hidden,
                                bool count) {
  if (!filter_) return goal;
  torch::NoGradGuard no_grad;
  return filter_->Apply(*policy_, obs, goal, hidden, count);
}

void Trainer::SetGoalProvider(std::shared_ptr<ValueBufferGoal> provider, int refresh_every) {
  INFOBOT_CHECK(refresh_every >= 1);
  goal_provider_ = std::move(provider);
  goal_refresh_every_ = refresh_every;
  goal_ = CurrentGoal();
}

torch::Tensor Trainer::CurrentGoal() {
  if (!goal_provider_) return io_.Goal();
  return goal_provider_->goal().unsqueeze(0).expand({io_.rows(), -1}).contiguous();
}

torch::Tensor Trainer::CurrentFinalGoal() { return goal_provider_ ? CurrentGoal() : io_.FinalGoal(); }

void Trainer::BeginUpdate() {
  if (!goal_provider_) return;
  if (updates_ % goal_refresh_every_ == 0) {
    goal_provider_->Refresh([this](const torch::Tensor& states) {
      const auto g = goal_provider_->goal().unsqueeze(0).expand({states.size(0), -1});
      torch::Tensor hidden;
      if (policy_->recurrent()) hidden = torch::zeros({states.size(0), policy_->hidden_size()});
      std::vector<int64_t> sizes{states.size(0)};
      for (int d : io_.shape().obs_shape) sizes.push_back(d);
      return policy_->Value(states.view(sizes), g, hidden);
    });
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

void Trainer::SetSignalling(double coef) {
  const auto& agents = env_.info().agents;
  utterance_component_ = agents.empty() ? -1 : agents[0].utterance_component;
  for (const auto& a : agents)
    if (a.utterance_component != utterance_component_) utterance_component_ = -1;  // no shared head
  signal_coef_ = utterance_component_ >= 0 ? coef : 0.0;
}

void Trainer::ResolveMessageBlocks(const std::string& option) {
  const auto& info = env_.info();
  const int A = info.num_agents();
  const auto& a0 = info.agents[0];
  SetSignalling(signal_coef_);  // resolves the shared utterance component (keeps the coefficient)
  const int V = a0.message_blocks > 0 ? a0.goal.size() / a0.message_blocks : 0;
  bool ok = utterance_component_ >= 0 && a0.message_blocks == A - 1 && V > 0 && V * (A - 1) == a0.goal.size();
  for (const auto& a : info.agents) ok = ok && a.goal.size() == a0.goal.size() && a.message_blocks == a0.message_blocks;
  if (!ok)
    throw ConfigError(option, info.name + "'s goal channel is not one message block per other agent with a shared utterance "
                                          "head (messages on the goal channel, e.g. message_channel \"goal\")");
  std::vector<int64_t> speakers;
  for (int i = 0; i < A; ++i)
    for (int k = 0; k < A; ++k)
      if (k != i) speakers.push_back(k);
  block_speaker_ = torch::tensor(speakers, torch::kInt64);
}

void Trainer::SetDifferentiableMessages(bool on) {
  differentiable_ = false;
  if (!on) return;
  ResolveMessageBlocks("/agent/comm/differentiable");
  differentiable_ = true;
}

void Trainer::SetGoalPrediction(double coef) {
  if (coef <= 0) return;
  INFOBOT_CHECK(updates_ == 0 && predictor_.is_empty());
  const auto& info = env_.info();
  if (info.label_names.empty())
    throw ConfigError("/agent/comm/predict_goal", info.name + " declares no labels (ScenarioInfo::label_names) to predict");
  ResolveMessageBlocks("/agent/comm/predict_goal");
  int64_t out = 0;
  label_sizes_.clear();
  for (const auto& values : info.label_values) {
    label_sizes_.push_back(static_cast<int64_t>(values.size()));
    out += label_sizes_.back();
  }
  const int64_t V = info.agents[0].goal.size() / (info.num_agents() - 1);
  predictor_ = torch::nn::Linear(V, out);
  policy_->register_module("goal_predictor", predictor_);
  predict_coef_ = coef;
  // The head's parameters join the flat buffer; no step has been taken, so the optimiser has no
  // state yet and only needs to be pointed at the new buffer.
  FlattenParameters();
  for (auto& group : optimizer_->param_groups()) group.params() = OptimizerParams();
}

torch::Tensor Trainer::GoalPredictionLoss(const torch::Tensor& goal, const torch::Tensor& labels, double* accuracy) const {
  INFOBOT_CHECK(!predictor_.is_empty());
  const auto& info = env_.info();
  const int64_t A = info.num_agents(), T = goal.size(0), N = goal.size(1), E = N / A;
  const int64_t V = info.agents[0].goal.size() / (A - 1), L = static_cast<int64_t>(label_sizes_.size());
  const auto blocks = goal.reshape({T, E, A * (A - 1), V});                // block (listener, speaker)
  const auto present = (blocks.detach().sum(-1) > 0.5);                     // a symbol was delivered
  const auto logits = torch::nn::functional::linear(blocks, predictor_->weight, predictor_->bias);  // [T, E, A, sizes]
  const auto speaker_labels = labels.view({T, E, A, L}).index_select(2, block_speaker_);  // [T, E, A, L]
  torch::Tensor total = torch::zeros({});
  int64_t off = 0, right = 0, counted = 0;
  for (int64_t l = 0; l < L; ++l) {
    const auto target = speaker_labels.select(-1, l);
    const auto mask = present & (target >= 0);
    const auto lp = torch::log_softmax(logits.narrow(-1, off, label_sizes_[l]), -1);
    const auto nll = -lp.gather(-1, target.clamp_min(0).unsqueeze(-1)).squeeze(-1);
    const auto m = mask.to(torch::kFloat32);
    const int64_t n = mask.sum().item<int64_t>();
    if (n > 0) {
      total = total + (nll * m).sum() / static_cast<double>(n);
      right += (lp.argmax(-1).eq(target) & mask).sum().item<int64_t>();
      counted += n;
    }
    off += label_sizes_[l];
  }
  if (accuracy) *accuracy = counted > 0 ? static_cast<double>(right) / static_cast<double>(counted) : 0.0;
  return total;
}

torch::Tensor Trainer::StraightThrough(const torch::Tensor& goal, const torch::Tensor& utter_probs,
                                       const torch::Tensor& said) const {
  const auto& info = env_.info();
  const int64_t A = info.num_agents(), T = goal.size(0), N = goal.size(1), E = N / A;
  const int64_t V = info.agents[0].goal.size() / (A - 1);
  if (T < 2) return goal;
  // The symbols' probabilities (silence, when there is one, is the last value and reads as zeros).
  const auto p = utter_probs.narrow(-1, 0, V).view({T, E, A, V});
  const auto st = p - p.detach();                                            // value 0, gradient 1
  const auto blocks = st.index_select(2, block_speaker_).view({T, E, A, A - 1, V});  // by listener
  const auto said_hot = torch::one_hot(said.clamp(0, V).view({T, E, A}), V + 1).narrow(-1, 0, V).to(goal.dtype());
  const auto said_blocks = said_hot.index_select(2, block_speaker_).view({T, E, A, A - 1, V});
  const auto g = goal.view({T, E, A, A - 1, V});
  // Block (t, listener, speaker) carries the speaker's symbol of step t - 1 when it equals it.
  const auto delivered = (g.narrow(0, 1, T - 1) * said_blocks.narrow(0, 0, T - 1)).sum(-1, true);
  const auto corr = delivered * blocks.narrow(0, 0, T - 1);
  return torch::cat({goal.narrow(0, 0, 1), (g.narrow(0, 1, T - 1) + corr).view({T - 1, N, (A - 1) * V})}, 0);
}

torch::Tensor Trainer::UtteranceInformation(const ActionDistribution& dist) const {
  INFOBOT_CHECK(utterance_component_ >= 0);
  const auto& lp = dist.log_probs()[utterance_component_];  // [rows, V]
  const auto p = lp.exp();
  const auto mean_p = p.mean(0);
  const auto h_mean = -(mean_p * torch::log(mean_p + 1e-8)).sum();
  const auto mean_h = -(p * lp).sum(-1).mean();
  return h_mean - mean_h;
}

torch::Tensor Trainer::Noise(int64_t rows) {
  if (!policy_->has_bottleneck()) return torch::Tensor();
  return at::normal(0.0, 1.0, {rows, policy_->z_dim()}, gen_);
}

UpdateStats Trainer::Finish(UpdateStats s) {
  s.update = ++updates_;
  s.env_steps = env_steps_;
  s.episodes = episodes_;
  AddWindowMeans(episode_log_, env_.info().metric_names, &s);
  return s;
}

EvalResult Trainer::Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const {
  return agents::Evaluate(policy_, scenario, options);
}

}  // namespace infobot::agents
