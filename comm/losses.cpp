// comm/losses.cpp — see losses.h.
#include "comm/losses.h"

#include "comm/gate.h"
#include "core/error.h"

namespace infobot::comm {

std::shared_ptr<CommLosses> CommLosses::Make(agents::Trainer& trainer, const agents::CommOptions& options) {
  const bool action_cost = options.kl_cost == "action", learned = options.habit == "learned";
  if (options.signal_coef <= 0 && !options.differentiable && options.predict_goal <= 0 && !action_cost && !learned)
    return nullptr;
  std::shared_ptr<CommLosses> c(new CommLosses(trainer.info()));
  const auto& agents = c->info_.agents;
  c->utterance_component_ = agents.empty() ? -1 : agents[0].utterance_component;
  for (const auto& a : agents)
    if (a.utterance_component != c->utterance_component_) c->utterance_component_ = -1;  // no shared head
  c->signal_coef_ = c->utterance_component_ >= 0 ? options.signal_coef : 0.0;
  if (options.differentiable) {
    c->ResolveMessageBlocks("/agent/comm/differentiable");
    c->differentiable_ = true;
  }
  if (options.predict_goal > 0) {
    const auto& info = c->info_;
    if (info.label_names.empty())
      throw ConfigError("/agent/comm/predict_goal",
                        info.name + " declares no labels (ScenarioInfo::label_names) to predict");
    c->ResolveMessageBlocks("/agent/comm/predict_goal");
    int64_t out = 0;
    for (const auto& values : info.label_values) {
      c->label_sizes_.push_back(static_cast<int64_t>(values.size()));
      out += c->label_sizes_.back();
    }
    const int64_t V = info.agents[0].goal.size() / (info.num_agents() - 1);
    c->predictor_ = torch::nn::Linear(V, out);
    trainer.AddHead("goal_predictor", c->predictor_.ptr());
    c->predict_coef_ = options.predict_goal;
  }
  if (action_cost) {
    for (const auto& a : c->info_.agents)
      if (a.message_blocks <= 0)
        throw ConfigError("/agent/comm/kl_cost", "\"action\" prices received messages; " + c->info_.name + "'s agent " +
                                                     a.name + " receives none on its goal channel");
    c->action_cost_ = true;
  }
  if (learned) c->MakeHabit(trainer);
  if (c->signal_coef_ == 0 && !c->differentiable_ && c->predict_coef_ == 0 && !c->action_cost_ && !c->habit_net_)
    return nullptr;
  return c;
}

void CommLosses::MakeHabit(agents::Trainer& trainer) {
  const auto& a0 = info_.agents[0];
  for (const auto& a : info_.agents) {
    if (a.continuous_actions.size() > 0 || a.discrete_actions.nvec() != a0.discrete_actions.nvec() ||
        a.observation.size() != a0.observation.size() || a.message_blocks <= 0)
      throw ConfigError("/agent/comm/habit", "the learned habit needs agents with messages, the same observation "
                                             "size and discrete actions only (" + info_.name + "'s agent " + a.name +
                                             " differs)");
  }
  int64_t logits = 0;
  for (int32_t n : a0.discrete_actions.nvec()) nvec_.push_back(n), logits += n;
  habit_net_ = torch::nn::Sequential(torch::nn::Linear(a0.observation.size(), 64), torch::nn::Tanh(),
                                     torch::nn::Linear(64, 64), torch::nn::Tanh(), torch::nn::Linear(64, logits));
  trainer.AddHead("habit", habit_net_.ptr());
}

agents::ActionDistribution CommLosses::Habit(const torch::Tensor& obs) {
  INFOBOT_CHECK(!habit_net_.is_empty());
  const auto logits = habit_net_->forward(obs.reshape({obs.size(0), -1}).to(torch::kFloat32));
  return agents::ActionDistribution(nvec_, logits, torch::Tensor(), torch::Tensor());
}

void CommLosses::ConnectFilter(agents::GoalFilter& filter) {
  auto* gate = dynamic_cast<MessageGate*>(&filter);
  if (!gate) return;
  if (habit_net_.is_empty()) {
    gate->SetHabit(nullptr);  // the withheld-messages habit
    return;
  }
  // By value: the gate may outlive this extension (an evaluation's, say).
  gate->SetHabit([net = habit_net_, nvec = nvec_](const torch::Tensor& obs) mutable {
    const auto logits = net->forward(obs.reshape({obs.size(0), -1}).to(torch::kFloat32));
    return agents::ActionDistribution(nvec, logits, torch::Tensor(), torch::Tensor());
  });
}

void CommLosses::ResolveMessageBlocks(const std::string& option) {
  const int A = info_.num_agents();
  const auto& a0 = info_.agents[0];
  const int V = a0.message_blocks > 0 ? a0.goal.size() / a0.message_blocks : 0;
  bool ok = utterance_component_ >= 0 && a0.message_blocks == A - 1 && V > 0 && V * (A - 1) == a0.goal.size();
  for (const auto& a : info_.agents) ok = ok && a.goal.size() == a0.goal.size() && a.message_blocks == a0.message_blocks;
  if (!ok)
    throw ConfigError(option, info_.name + "'s goal channel is not one message block per other agent with a shared "
                                           "utterance head (messages on the goal channel, e.g. message_channel \"goal\")");
  std::vector<int64_t> speakers;
  for (int i = 0; i < A; ++i)
    for (int k = 0; k < A; ++k)
      if (k != i) speakers.push_back(k);
  block_speaker_ = torch::tensor(speakers, torch::kInt64);
}

void CommLosses::Prepare(agents::PolicyImpl& policy, const agents::Rollout& r, agents::PolicyOutput* out) {
  prediction_loss_ = torch::Tensor();
  habit_.reset();
  rollout_obs_ = habit_net_ ? r.obs.reshape({r.obs.size(0) * r.obs.size(1), -1}) : torch::Tensor();
  if (action_cost_) {  // the habit over the rollout (every message withheld, the same noise, or learned); no gradient
    torch::NoGradGuard no_grad;
    habit_.emplace(habit_net_ ? Habit(rollout_obs_)
                              : policy.Sequence(r.obs, torch::zeros_like(r.goal), r.h0, r.starts, r.eps).dist);
  }
  if (!differentiable_ && predict_coef_ == 0) return;
  // The messages, straight-through: gradients reach the speakers of t - 1.
  const int64_t T = r.goal.size(0), N = r.goal.size(1);
  const auto probs = out->dist.log_probs()[utterance_component_].exp().view({T, N, -1});
  const auto said = r.discrete.select(-1, utterance_component_);
  const auto st_goal = StraightThrough(r.goal, probs, said);
  if (predict_coef_ > 0) {  // the listeners predict each speaker's goal from its message
    double accuracy = 0;
    prediction_loss_ = GoalPredictionLoss(st_goal, r.labels, &accuracy);
    accuracy_ = accuracy;
  }
  // The same forward pass again, on messages whose gradient reaches the speakers' utterance heads.
  if (differentiable_) *out = policy.Sequence(r.obs, st_goal, r.h0, r.starts, r.eps);
}

torch::Tensor CommLosses::StepCost(agents::PolicyImpl& policy, const torch::Tensor& obs, const torch::Tensor& goal,
                                   const torch::Tensor& hidden, const torch::Tensor& eps, const agents::PolicyOutput& out) {
  torch::NoGradGuard no_grad;
  if (habit_net_) return out.dist.KL(Habit(obs));
  const auto habit = policy.Infer(obs, torch::zeros_like(goal), hidden, eps, /*with_value=*/false).dist;
  return out.dist.KL(habit);
}

std::vector<agents::LossTerm> CommLosses::Terms(const agents::PolicyOutput& out) {
  std::vector<agents::LossTerm> terms;
  if (habit_)  // the action-level cost: the gradient reaches the message-conditioned side only
    terms.push_back({"the action-level KL", out.dist.KL(*habit_).mean(), 1.0, "action_kl", /*times_beta=*/true});
  if (rollout_obs_.defined()) {  // the learned habit's distillation: the gradient reaches the habit only
    std::vector<torch::Tensor> lp;
    for (const auto& l : out.dist.log_probs()) lp.push_back(l.detach());
    const agents::ActionDistribution target(nvec_, torch::cat(lp, -1), torch::Tensor(), torch::Tensor());
    terms.push_back({"the habit's distillation loss", target.KL(Habit(rollout_obs_)).mean(), 1.0, "habit_distill"});
  }
  if (signal_coef_ > 0)  // positive signalling: reward informative utterances
    terms.push_back({"the utterance information", UtteranceInformation(out.dist), -signal_coef_, "utterance_info"});
  if (prediction_loss_.defined())
    terms.push_back({"the goal-prediction loss", prediction_loss_, predict_coef_, "goal_prediction"});
  return terms;
}

std::vector<std::pair<std::string, double>> CommLosses::Stats() const {
  if (!prediction_loss_.defined()) return {};
  return {{"goal_accuracy", accuracy_}};
}

torch::Tensor CommLosses::GoalPredictionLoss(const torch::Tensor& goal, const torch::Tensor& labels,
                                             double* accuracy) const {
  INFOBOT_CHECK(!predictor_.is_empty());
  const int64_t A = info_.num_agents(), T = goal.size(0), N = goal.size(1), E = N / A;
  const int64_t V = info_.agents[0].goal.size() / (A - 1), L = static_cast<int64_t>(label_sizes_.size());
  const auto blocks = goal.reshape({T, E, A * (A - 1), V});  // block (listener, speaker)
  const auto present = (blocks.detach().sum(-1) > 0.5);      // a symbol was delivered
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

torch::Tensor CommLosses::StraightThrough(const torch::Tensor& goal, const torch::Tensor& utter_probs,
                                          const torch::Tensor& said) const {
  INFOBOT_CHECK(block_speaker_.defined());
  const int64_t A = info_.num_agents(), T = goal.size(0), N = goal.size(1), E = N / A;
  const int64_t V = info_.agents[0].goal.size() / (A - 1);
  if (T < 2) return goal;
  // The symbols' probabilities (silence, when there is one, is the last value and reads as zeros).
  const auto p = utter_probs.narrow(-1, 0, V).view({T, E, A, V});
  const auto st = p - p.detach();                                                    // value 0, gradient 1
  const auto blocks = st.index_select(2, block_speaker_).view({T, E, A, A - 1, V});  // by listener
  const auto said_hot = torch::one_hot(said.clamp(0, V).view({T, E, A}), V + 1).narrow(-1, 0, V).to(goal.dtype());
  const auto said_blocks = said_hot.index_select(2, block_speaker_).view({T, E, A, A - 1, V});
  const auto g = goal.view({T, E, A, A - 1, V});
  // Block (t, listener, speaker) carries the speaker's symbol of step t - 1 when it equals it.
  const auto delivered = (g.narrow(0, 1, T - 1) * said_blocks.narrow(0, 0, T - 1)).sum(-1, true);
  const auto corr = delivered * blocks.narrow(0, 0, T - 1);
  return torch::cat({goal.narrow(0, 0, 1), (g.narrow(0, 1, T - 1) + corr).view({T - 1, N, (A - 1) * V})}, 0);
}

torch::Tensor CommLosses::UtteranceInformation(const agents::ActionDistribution& dist) const {
  INFOBOT_CHECK(utterance_component_ >= 0);
  const auto& lp = dist.log_probs()[utterance_component_];  // [rows, V]
  const auto p = lp.exp();
  const auto mean_p = p.mean(0);
  const auto h_mean = -(mean_p * torch::log(mean_p + 1e-8)).sum();
  const auto mean_h = -(p * lp).sum(-1).mean();
  return h_mean - mean_h;
}

}  // namespace infobot::comm
