// agents/random.cpp — see random.h.
#include "agents/random.h"

#include <algorithm>
#include <cstring>

#include "agents/checkpoint.h"
#include "agents/trainer_registry.h"
#include "core/error.h"

namespace infobot::agents {

RandomAgent::RandomAgent(scenarios::VectorEnv& env, uint64_t seed)
    : env_(env), policy_(env.info(), SeedFor(seed, 1u << 30)) {
  env_.Reset();
}

UpdateStats RandomAgent::Update() {
  policy_.Act(env_);
  env_.Step();
  env_steps_ += env_.num_envs();
  const size_t M = env_.info().metric_names.size();
  for (int i = 0; i < env_.num_envs(); ++i) {
    if (!env_.episode_done()[i]) continue;
    EpisodeRecord r;
    r.ret = env_.episode_return()[i];
    r.length = env_.episode_length()[i];
    r.metrics.assign(env_.episode_metrics() + i * M, env_.episode_metrics() + (i + 1) * M);
    episode_log_.push_back(std::move(r));
    if (episode_log_.size() > kWindow) episode_log_.pop_front();
    ++episodes_;
  }
  UpdateStats s;
  s.update = ++updates_;
  s.env_steps = env_steps_;
  s.episodes = episodes_;
  AddWindowMeans(episode_log_, env_.info().metric_names, &s);
  return s;
}

Json RandomAgent::Metadata() const {
  return Json{{"format", "infobot-checkpoint-2"},
              {"algorithm", algorithm()},
              {"scenario", env_.info().name},
              {"num_envs", env_.num_envs()}};
}

void RandomAgent::SaveCheckpoint(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  archive.write("metadata", c10::IValue(Metadata().dump()));
  uint64_t state[4];
  policy_.GetState(state);
  auto gen = torch::empty({4}, torch::kInt64);
  std::memcpy(gen.data_ptr<int64_t>(), state, sizeof state);
  archive.write("generator", gen);
  const auto env_state = env_.SaveState();
  archive.write("env_state", torch::from_blob(const_cast<uint8_t*>(env_state.data()),
                                              {static_cast<int64_t>(env_state.size())}, torch::kUInt8)
                                 .clone());
  archive.write("counters", torch::tensor({env_steps_, updates_, episodes_}, torch::kInt64));
  archive.write("episodes", PackEpisodes(episode_log_));
  SaveArchiveAtomic(archive, path);
}

void RandomAgent::LoadCheckpoint(const std::string& path) {
  torch::serialize::InputArchive archive;
  CheckMetadata(path, OpenCheckpoint(path, "checkpoint", &archive), Metadata(),
                {"format", "algorithm", "scenario", "num_envs"});
  try {
    auto fresh = [&](const char* key) {
      torch::Tensor x;
      archive.read(key, x);
      return x;
    };
    const auto gen = fresh("generator");
    if (gen.scalar_type() != torch::kInt64 || gen.numel() != 4)
      throw RuntimeError("checkpoint " + path + " holds a malformed generator state");
    uint64_t state[4];
    std::memcpy(state, gen.data_ptr<int64_t>(), sizeof state);
    policy_.SetState(state);
    const auto env_state = fresh("env_state");
    std::vector<uint8_t> bytes(env_state.data_ptr<uint8_t>(), env_state.data_ptr<uint8_t>() + env_state.numel());
    env_.LoadState(bytes);
    const auto counters = fresh("counters");
    env_steps_ = counters[0].item<int64_t>();
    updates_ = counters[1].item<int64_t>();
    episodes_ = counters[2].item<int64_t>();
    episode_log_ = UnpackEpisodes(fresh("episodes"), env_.info().metric_names.size());
  } catch (const c10::Error& e) {
    throw RuntimeError("checkpoint " + path + " is incomplete or corrupt: " + std::string(e.what_without_backtrace()));
  }
}

EvalResult RandomAgent::Evaluate(const scenarios::ScenarioPtr& s, const EvalOptions& options) const {
  const int B = std::min(options.episodes, 16);
  EvalResult out;
  if (B <= 0) return out;
  scenarios::VectorEnv env(s, B, options.seed, 1000000);
  if (options.withhold_messages) {
    const size_t a = static_cast<size_t>(s->info().num_agents());
    std::fill(env.delivery(), env.delivery() + static_cast<size_t>(B) * a * a, 0);
  }
  scenarios::RandomPolicy policy(s->info(), SeedFor(options.seed, 77));
  const size_t M = s->info().metric_names.size();
  std::vector<double> sums(M, 0.0);
  std::vector<int> target(B), count(B, 0);
  for (int i = 0; i < B; ++i) target[i] = (options.episodes + i) / B;
  double ret = 0, len = 0;
  int n = 0;
  env.Reset();
  while (n < options.episodes) {
    policy.Act(env);
    env.Step();
    for (int i = 0; i < B; ++i) {
      if (!env.episode_done()[i] || count[i] >= target[i]) continue;
      ++count[i];
      ++n;
      ret += env.episode_return()[i];
      len += env.episode_length()[i];
      for (size_t m = 0; m < M; ++m) sums[m] += env.episode_metrics()[i * M + m];
    }
  }
  out.episodes = n;
  out.mean_return = ret / n;
  out.mean_length = len / n;
  for (size_t m = 0; m < M; ++m) out.metrics.emplace_back(s->info().metric_names[m], sums[m] / n);
  return out;
}

INFOBOT_REGISTER_TRAINER(kRandomTrainer, "random", [](const AgentContext& c) -> std::unique_ptr<Agent> {
  return std::make_unique<RandomAgent>(c.env, c.seed);
});

}  // namespace infobot::agents
