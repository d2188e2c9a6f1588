// agents/env_tensors.cpp — see env_tensors.h.
#include "agents/env_tensors.h"

#include <cmath>
#include <cstring>

#include "core/error.h"

namespace infobot::agents {

using scenarios::ScenarioInfo;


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
  shape_.vocabulary = static_cast<int>(a0.goal_vocabulary.size());
  for (int32_t n : a0.discrete_actions.nvec()) shape_.nvec.push_back(n);
  shape_.box_dim = a0.continuous_actions.size();
  shape_.agents = agents_;
}

torch::Tensor EnvTensors::Rows(const float* data, int per_agent_size) const {
  // The buffers are [B][A][size]; rows are B*A. One copy, no per-row work.
  return torch::from_blob(const_cast<float*>(data), {rows_, per_agent_size}, torch::kFloat32).clone();
}

torch::Tensor EnvTensors::ObsRows(const float* data) const {
  std::vector<int64_t> sizes{rows_};
  for (int d : shape_.obs_shape) sizes.push_back(d);
  int64_t n = 1;
  for (int d : shape_.obs_shape) n *= d;
  return Rows(data, static_cast<int>(n)).view(sizes);
}
torch::Tensor EnvTensors::Obs() const { return ObsRows(env_.obs()); }
torch::Tensor EnvTensors::FinalObs() const { return ObsRows(env_.final_obs()); }
torch::Tensor EnvTensors::Goal() const {
  return shape_.goal_dim > 0 ? Rows(env_.goal(), shape_.goal_dim) : torch::zeros({rows_, 0});
}
torch::Tensor EnvTensors::FinalGoal() const {
  return shape_.goal_dim > 0 ? Rows(env_.final_goal(), shape_.goal_dim) : torch::zeros({rows_, 0});
}
torch::Tensor EnvTensors::NextObs() const {
  auto next = Obs();
  const auto done = Done();
  if (!done.any().item<bool>()) return next;
  auto mask = done.to(torch::kBool);
  for (int64_t d = 1; d < next.dim(); ++d) mask = mask.unsqueeze(-1);
  return torch::where(mask, FinalObs(), next);
}
torch::Tensor EnvTensors::DiscreteActions() const {
  const int64_t K = static_cast<int64_t>(shape_.nvec.size());
  if (K == 0) return torch::zeros({rows_, 0}, torch::kInt64);
  return torch::from_blob(env_.discrete_actions(), {rows_, K}, torch::kInt32).to(torch::kInt64);
}
torch::Tensor EnvTensors::ContinuousActions() const {
  if (shape_.box_dim == 0) return torch::zeros({rows_, 0});
  return Rows(env_.continuous_actions(), shape_.box_dim);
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
torch::Tensor EnvTensors::TimeLimitEnd() const { return Truncated() * (1.0 - Terminated()); }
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

void CollectEpisodes(const scenarios::VectorEnv& env, std::deque<EpisodeRecord>* log, size_t window, int64_t* count) {
  const size_t M = env.info().metric_names.size();
  for (int i = 0; i < env.num_envs(); ++i) {
    if (!env.episode_done()[i]) continue;
    EpisodeRecord r;
    r.ret = env.episode_return()[i];
    r.length = env.episode_length()[i];
    r.metrics.assign(env.episode_metrics() + i * M, env.episode_metrics() + (i + 1) * M);
    log->push_back(std::move(r));
    if (log->size() > window) log->pop_front();
    ++*count;
  }
}

void EnvTensors::CollectEpisodes(std::deque<EpisodeRecord>* log, size_t window, int64_t* count) const {
  agents::CollectEpisodes(env_, log, window, count);
}

}  // namespace infobot::agents
