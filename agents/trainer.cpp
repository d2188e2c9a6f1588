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
// EnvTensors

EnvTensors::EnvTensors(scenarios::VectorEnv& env) : env_(env) {
  const ScenarioInfo& in = env.info();
  agents_ = in.num_agents();
  rows_ = env.num_envs() * agents_;
  const auto& a0 = in.agents[0];
  for (const auto& a : in.agents) {
    if (a.observation.shape() != a0.observation.shape() || a.goal.size() != a0.goal.size() ||
        a.discrete_actions.nvec() != a0.discrete_actions.nvec() ||
        a.continuous_actions.size() != a0.continuous_actions.size())
      throw ConfigError("/scenario", in.name + ": agents declare different spaces (agent \"" + a.name + "\" vs \"" +
                                         a0.name + "\"); parameter sharing needs identical spaces");
  }
  shape_.obs_shape = a0.observation.shape();
  shape_.goal_dim = a0.goal.size();
  for (int32_t n : a0.discrete_actions.nvec()) shape_.nvec.push_back(n);
  shape_.box_dim = a0.continuous_actions.size();
  shape_.agents = agents_;
}

torch::Tensor EnvTensors::Rows(const float* data, int per_agent_size) const {
  // The buffers are [B][A][size]; rows are B*A. One copy, no per-row work.
  return torch::from_blob(const_cast<float*>(data), {rows_, per_agent_size}, torch::kFloat32).clone();
}

torch::Tensor EnvTensors::Obs() const {
  std::vector<int64_t> sizes{rows_};
  for (int d : shape_.obs_shape) sizes.push_back(d);
  int64_t n = 1;
  for (int d : shape_.obs_shape) n *= d;
  return Rows(env_.obs(), static_cast<int>(n)).view(sizes);
}
torch::Tensor EnvTensors::FinalObs() const {
  std::vector<int64_t> sizes{rows_};
  for (int d : shape_.obs_shape) sizes.push_back(d);
  int64_t n = 1;
  for (int d : shape_.obs_shape) n *= d;
  return Rows(env_.final_obs(), static_cast<int>(n)).view(sizes);
}
torch::Tensor EnvTensors::Goal() const {
  return shape_.goal_dim > 0 ? Rows(env_.goal(), shape_.goal_dim) : torch::zeros({rows_, 0});
}
torch::Tensor EnvTensors::FinalGoal() const {
  return shape_.goal_dim > 0 ? Rows(env_.final_goal(), shape_.goal_dim) : torch::zeros({rows_, 0});
}
torch::Tensor EnvTensors::Reward() const { return Rows(env_.reward(), 1).view({rows_}); }

namespace {
torch::Tensor PerAgent(const uint8_t* flags, int B, int A) {
  auto t = torch::from_blob(const_cast<uint8_t*>(flags), {B}, torch::kUInt8).to(torch::kFloat32);
  return t.repeat_interleave(A);
}
}  // namespace

torch::Tensor EnvTensors::Terminated() const { return PerAgent(env_.terminated(), env_.num_envs(), agents_); }
torch::Tensor EnvTensors::Truncated() const { return PerAgent(env_.truncated(), env_.num_envs(), agents_); }
torch::Tensor EnvTensors::Done() const { return PerAgent(env_.episode_done(), env_.num_envs(), agents_); }
torch::Tensor EnvTensors::Labels() const {
  const int64_t L = static_cast<int64_t>(env_.info().label_names.size());
  if (L == 0) return torch::zeros({rows_, 0}, torch::kInt64);
  return torch::from_blob(const_cast<int32_t*>(env_.labels()), {rows_, L}, torch::kInt32).to(torch::kInt64);
}

void EnvTensors::WriteActions(const torch::Tensor& discrete, const torch::Tensor& continuous) {
  if (discrete.defined() && discrete.numel() > 0) {
    const auto d = discrete.to(torch::kInt32).contiguous();
    std::memcpy(env_.discrete_actions(), d.data_ptr<int32_t>(), sizeof(int32_t) * d.numel());
  }
  if (continuous.defined() && continuous.numel() > 0) {
    const auto& box = env_.info().agents[0].continuous_actions;
    auto c = continuous.contiguous();
    if (std::isfinite(box.low()) && std::isfinite(box.high())) c = c.clamp(box.low(), box.high()).contiguous();
    std::memcpy(env_.continuous_actions(), c.data_ptr<float>(), sizeof(float) * c.numel());
  }
}

void EnvTensors::CollectEpisodes(std::deque<EpisodeRecord>* log, size_t window, int64_t* count) const {
  const size_t M = env_.info().metric_names.size();
  for (int i = 0; i < env_.num_envs(); ++i) {
    if (!env_.episode_done()[i]) continue;
    EpisodeRecord r;
    r.ret = env_.episode_return()[i];
    r.length = env_.episode_length()[i];
    r.metrics.assign(env_.episode_metrics() + i * M, env_.episode_metrics() + (i + 1) * M);
    log->push_back(std::move(r));
    if (log->size() > window) log->pop_front();
    ++*count;
  }
}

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
  if (!episode_log_.empty()) {
    const auto& names = env_.info().metric_names;
    std::vector<double> m(names.size(), 0.0);
    for (const auto& e : episode_log_) {
      s.mean_return += e.ret;
      s.mean_length += e.length;
      for (size_t k = 0; k < names.size(); ++k) m[k] += e.metrics[k];
    }
    const double n = static_cast<double>(episode_log_.size());
    s.mean_return /= n;
    s.mean_length /= n;
    for (size_t k = 0; k < names.size(); ++k) s.episode_metrics.emplace_back(names[k], m[k] / n);
  }
  return s;
}

Json Trainer::Metadata() const {
  return Json{{"format", "infobot-checkpoint-2"},
              {"algorithm", algorithm()},
              {"scenario", env_.info().name},
              {"num_envs", env_.num_envs()},
              {"network", policy_->options().ToJson()},
              {"shape", policy_->shape().ToJson()},
              {"goal_predictor", predicts_goal()}};
}

void Trainer::SaveCheckpoint(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  archive.write("metadata", c10::IValue(Metadata().dump()));
  torch::serialize::OutputArchive net;
  policy_->save(net);
  archive.write("policy", net);
  torch::serialize::OutputArchive opt;
  optimizer_->save(opt);
  archive.write("optimizer", opt);
  archive.write("generator", gen_.get_state());
  const auto env_state = env_.SaveState();
  archive.write("env_state", torch::from_blob(const_cast<uint8_t*>(env_state.data()),
                                              {static_cast<int64_t>(env_state.size())}, torch::kUInt8)
                                 .clone());
  archive.write("counters", torch::tensor({env_steps_, updates_, episodes_}, torch::kInt64));
  archive.write("obs", obs_);
  archive.write("goal", goal_);
  if (hidden_.defined()) archive.write("hidden", hidden_);
  // Episode window (returns, lengths, metrics), so reported means continue seamlessly.
  std::vector<float> flat;
  for (const auto& e : episode_log_) {
    flat.push_back(e.ret);
    flat.push_back(static_cast<float>(e.length));
    flat.insert(flat.end(), e.metrics.begin(), e.metrics.end());
  }
  auto episodes = torch::zeros({static_cast<int64_t>(flat.size())}, torch::kFloat32);
  if (!flat.empty()) std::memcpy(episodes.data_ptr<float>(), flat.data(), sizeof(float) * flat.size());
  archive.write("episodes", episodes);

  const std::string tmp = path + ".tmp";
  try {
    archive.save_to(tmp);
  } catch (const c10::Error& e) {
    std::remove(tmp.c_str());
    throw RuntimeError("cannot write checkpoint " + path + " (is the folder writable and the disk not full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw RuntimeError("cannot move the checkpoint into place at " + path);
  }
}

void Trainer::LoadCheckpoint(const std::string& path) {
  torch::serialize::InputArchive archive;
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw RuntimeError("checkpoint " + path + " does not exist or is not readable");
  }
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw RuntimeError("checkpoint " + path + " is corrupt or not an infobot checkpoint (cannot be read as one)");
  }
  c10::IValue meta_value;
  if (!archive.try_read("metadata", meta_value) || !meta_value.isString())
    throw RuntimeError("checkpoint " + path + " has no infobot metadata (not an infobot checkpoint)");
  const Json meta = Json::parse(meta_value.toStringRef(), nullptr, false);
  const Json want = Metadata();
  for (const char* key : {"format", "algorithm", "scenario", "num_envs", "network", "shape", "goal_predictor"}) {
    const bool optional = std::string(key) == "goal_predictor" && !meta.is_discarded() && !meta.contains(key);
    if (optional && !want[key].get<bool>()) continue;  // written before the head existed: none
    if (meta.is_discarded() || !meta.contains(key) || meta[key] != want[key])
      throw RuntimeError("checkpoint " + path + " does not match this run: its " + key + " is " +
                         (meta.is_discarded() || !meta.contains(key) ? std::string("missing") : meta[key].dump()) +
                         ", this run's is " + want[key].dump());
  }
  try {
    torch::serialize::InputArchive net, opt;
    archive.read("policy", net);
    policy_->load(net);
    FlattenParameters();  // loading gave the parameters new storage: point them back into the buffer
    archive.read("optimizer", opt);
    optimizer_->load(opt);
    // InputArchive::read into a defined tensor calls set_(), which needs the same dtype: read
    // every entry into a fresh tensor.
    auto fresh = [&](const char* key) {
      torch::Tensor x;
      archive.read(key, x);
      return x;
    };
    gen_.set_state(fresh("generator"));
    const auto env_state = fresh("env_state");
    std::vector<uint8_t> bytes(env_state.data_ptr<uint8_t>(), env_state.data_ptr<uint8_t>() + env_state.numel());
    env_.LoadState(bytes);
    const auto counters = fresh("counters");
    env_steps_ = counters[0].item<int64_t>();
    updates_ = counters[1].item<int64_t>();
    episodes_ = counters[2].item<int64_t>();
    obs_ = fresh("obs");
    goal_ = fresh("goal");
    if (hidden_.defined()) hidden_ = fresh("hidden");
    const auto t = fresh("episodes");
    episode_log_.clear();
    const size_t M = env_.info().metric_names.size();
    const float* p = t.data_ptr<float>();
    for (int64_t i = 0; i + static_cast<int64_t>(2 + M) <= t.numel(); i += static_cast<int64_t>(2 + M)) {
      EpisodeRecord r;
      r.ret = p[i];
      r.length = static_cast<int>(p[i + 1]);
      r.metrics.assign(p + i + 2, p + i + 2 + M);
      episode_log_.push_back(std::move(r));
    }
  } catch (const c10::Error& e) {
    throw RuntimeError("checkpoint " + path + " is incomplete or corrupt: " + std::string(e.what_without_backtrace()));
  }
}

// ---------------------------------------------------------------------------------------------
// Bonuses

uint64_t HashRow(const float* data, int64_t n) {
  uint64_t h = 0xcbf29ce484222325ull;
  const auto* p = reinterpret_cast<const unsigned char*>(data);
  for (int64_t i = 0; i < n * static_cast<int64_t>(sizeof(float)); ++i) h = (h ^ p[i]) * 0x100000001B3ull;
  return h;
}

namespace {
// 1 / sqrt(c(s)) with c(s) = visits so far, starting at 1; then counts this visit.
torch::Tensor InverseSqrtCounts(const torch::Tensor& obs, std::unordered_map<uint64_t, int64_t>& counts) {
  const auto flat = obs.flatten(1).contiguous();
  const int64_t N = flat.size(0), D = flat.size(1);
  auto out = torch::empty({N});
  for (int64_t i = 0; i < N; ++i) {
    int64_t& c = counts.try_emplace(HashRow(flat.data_ptr<float>() + i * D, D), 1).first->second;
    out[i] = 1.0 / std::sqrt(static_cast<double>(c));
    ++c;
  }
  return out;
}
}  // namespace

torch::Tensor CountBonus::Compute(const torch::Tensor& obs, const torch::Tensor&) {
  return beta_ * InverseSqrtCounts(obs, counts_);
}

std::shared_ptr<InfoBotBonus> InfoBotBonus::FromCheckpoint(const std::string& path, const NetworkShape& shape,
                                                           double beta) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error&) {
    throw RuntimeError("encoder checkpoint " + path + " is missing, corrupt or not an infobot checkpoint");
  }
  c10::IValue meta_value;
  if (!archive.try_read("metadata", meta_value) || !meta_value.isString())
    throw RuntimeError("encoder checkpoint " + path + " has no infobot metadata");
  const Json meta = Json::parse(meta_value.toStringRef());
  const NetworkOptions options = NetworkOptions::FromJson(meta["network"], "/checkpoint/network");
  if (options.bottleneck != "kl") throw RuntimeError("encoder checkpoint " + path + " has no bottleneck to transfer");
  if (meta["shape"] != shape.ToJson())
    throw RuntimeError("encoder checkpoint " + path + " was trained on observations/goals " + meta["shape"].dump() +
                       "; this task has " + shape.ToJson().dump());
  Policy frozen(shape, options);
  torch::serialize::InputArchive net;
  archive.read("policy", net);
  frozen->load(net);
  frozen->eval();
  for (auto& p : frozen->parameters()) p.set_requires_grad(false);
  return std::make_shared<InfoBotBonus>(frozen, beta);
}

torch::Tensor InfoBotBonus::Compute(const torch::Tensor& obs, const torch::Tensor& goal) {
  torch::NoGradGuard no_grad;
  torch::Tensor hidden;
  if (frozen_->recurrent()) hidden = torch::zeros({obs.size(0), frozen_->hidden_size()});
  const auto out = frozen_->forward(obs, goal, hidden, torch::Tensor());
  return beta_ * out.kl * InverseSqrtCounts(obs, counts_);
}

}  // namespace infobot::agents
