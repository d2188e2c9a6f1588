// agents/sac_state.cpp — SAC's checkpoints and evaluation (sac.h lists the checkpoint's entries).
#include <cmath>
#include <iostream>

#include "agents/checkpoint.h"
#include "agents/flat_params.h"
#include "agents/sac.h"
#include "core/error.h"

namespace infobot::agents {

Json SAC::Metadata() const {
  return Json{{"format", "infobot-checkpoint-2"},
              {"algorithm", algorithm()},
              {"scenario", env_.info().name},
              {"num_envs", env_.num_envs()},
              {"network", network_.ToJson()},
              {"shape", {{"obs", D_}, {"goal", G_}, {"action", A_}, {"low", low_}, {"high", high_}}},
              {"goal_provider", goal_provider_ != nullptr},
              {"replay_capacity", replay_.capacity()},
              {"replay", options_.save_replay}};
}

void SAC::SaveCheckpoint(const std::string& path) const {
  torch::serialize::OutputArchive archive;
  archive.write("metadata", c10::IValue(Metadata().dump()));
  auto module = [&](const char* key, const torch::nn::Module& m) {
    torch::serialize::OutputArchive sub;
    m.save(sub);
    archive.write(key, sub);
  };
  auto optimiser = [&](const char* key, const torch::optim::Optimizer& o) {
    torch::serialize::OutputArchive sub;
    o.save(sub);
    archive.write(key, sub);
  };
  module("actor", *actor_);
  module("critic", *critic_);
  module("target", *target_);
  optimiser("actor_optimizer", *actor_opt_);
  optimiser("critic_optimizer", *critic_opt_);
  optimiser("alpha_optimizer", *alpha_opt_);
  archive.write("log_alpha", log_alpha_.detach().clone());
  archive.write("generator", gen_.get_state());
  WriteEnvState(archive, env_);
  archive.write("counters", torch::tensor({env_steps_, updates_, episodes_}, torch::kInt64));
  archive.write("sac_counters", torch::tensor({gradient_steps_, learning_resumes_}, torch::kInt64));
  archive.write("sac_state", torch::tensor({owed_, alpha_}, torch::kFloat64));
  archive.write("obs", obs_);
  archive.write("episodes", PackEpisodes(episode_log_));
  if (options_.save_replay) {
    // A slice of the block would be written with its whole storage: clone a partial buffer only.
    archive.write("replay", replay_.size() < replay_.capacity() ? replay_.Filled().clone() : replay_.Filled());
    archive.write("replay_next", torch::tensor({replay_.next()}, torch::kInt64));
  }
  if (goal_provider_) {
    torch::serialize::OutputArchive g;
    goal_provider_->Save(g);
    archive.write("goal_provider", g);
  }
  SaveArchiveAtomic(archive, path);
}

void SAC::LoadCheckpoint(const std::string& path) {
  torch::serialize::InputArchive archive;
  Json meta = OpenCheckpoint(path, "checkpoint", &archive);
  const Json want = Metadata();
  CheckMetadata(path, meta, want, {"format", "algorithm", "scenario", "num_envs", "network", "shape", "goal_provider",
                                   "replay_capacity"});
  const Json replay = meta.contains("replay") ? meta["replay"] : Json(false);
  if (!replay.is_boolean())
    throw RuntimeError("checkpoint " + path + " has malformed metadata: its replay is " + replay.dump() +
                       ", expected true or false");
  const bool has_replay = replay.get<bool>();
  const std::string file = "checkpoint " + path;
  ReadEntries("checkpoint " + path, [&] {
    LoadModule(archive, "actor", *actor_, file);
    LoadModule(archive, "critic", *critic_, file);
    LoadModule(archive, "target", *target_, file);
    FlattenModule(*actor_, &actor_params_, &actor_grads_);  // loading gave the parameters new storage
    FlattenModule(*critic_, &critic_params_, &critic_grads_);
    FlattenModule(*target_, &target_params_, &target_grads_);
    LoadOptimizer(archive, "actor_optimizer", *actor_opt_, file);
    LoadOptimizer(archive, "critic_optimizer", *critic_opt_, file);
    LoadOptimizer(archive, "alpha_optimizer", *alpha_opt_, file);
    {
      torch::NoGradGuard no_grad;
      log_alpha_.copy_(ReadLike(archive, "log_alpha", log_alpha_.detach(), file));
    }
    gen_.set_state(ReadTensor(archive, "generator"));
    ReadEnvState(archive, env_);
    const auto counters = ReadCounters(archive, file);
    env_steps_ = counters[0];
    updates_ = counters[1];
    episodes_ = counters[2];
    const auto steps = ReadLike(archive, "sac_counters", torch::zeros({2}, torch::kInt64), file);
    const auto state = ReadLike(archive, "sac_state", torch::zeros({2}, torch::kFloat64), file);
    gradient_steps_ = steps[0].item<int64_t>();
    learning_resumes_ = steps[1].item<int64_t>();
    owed_ = state[0].item<double>();
    alpha_ = state[1].item<double>();
    // Written so that NaN fails every test.
    const bool in_range = gradient_steps_ >= 0 && learning_resumes_ >= 0 &&
                          learning_resumes_ <= env_steps_ + options_.learning_starts && owed_ >= 0 && owed_ < 1 &&
                          alpha_ >= 0 && std::isfinite(alpha_) && std::isfinite(log_alpha_.item<double>());
    if (!in_range)
      throw RuntimeError(file + " holds out-of-range SAC counters (gradient steps, the resume point, the owed "
                                "fraction of a step or the temperature)");
    obs_ = ReadLike(archive, "obs", obs_, file);
    episode_log_ = UnpackEpisodes(ReadTensor(archive, "episodes"), env_.info().metric_names.size(), file);
    replay_.Clear();
    if (has_replay) {
      const auto next = ReadLike(archive, "replay_next", torch::zeros({1}, torch::kInt64), file);
      replay_.Load(ReadTensor(archive, "replay"), next[0].item<int64_t>(), file);
    } else {
      std::cerr << "note: checkpoint " << path << " holds no replay buffer (save_replay false); the run refills it and "
                << "takes no gradient step until it holds learning_starts transitions, so it does not continue the "
                << "exact trajectory\n";
    }
    if (goal_provider_) {
      torch::serialize::InputArchive g;
      archive.read("goal_provider", g);
      goal_provider_->Load(g, file);
    }
    goal_ = CurrentGoal();
  });
  if (!has_replay) learning_resumes_ = env_steps_ + options_.learning_starts;  // learning_starts fresh transitions (sac.h)
}

EvalResult SAC::Evaluate(const scenarios::ScenarioPtr& scenario, const EvalOptions& options) const {
  NetworkShape shape = io_.shape();
  shape.goal_dim = G_;
  shape.vocabulary = 0;  // SAC reads no instructions (its actions are boxes; the puddle world's are not)
  EvalOptions o = options;
  if (goal_provider_) o.goal = goal_provider_->goal();  // the current choice, frozen for the evaluation
  const auto actor = actor_.ptr();
  const int D = D_, A = A_;
  auto act = [&](EnvTensors& io, const torch::Tensor& goal, bool greedy, at::Generator& gen) {
    const int64_t N = io.rows();
    torch::Tensor eps_z, eps_a;
    if (!greedy) {
      if (actor->has_bottleneck()) eps_z = at::normal(0.0, 1.0, {N, actor->z_dim()}, gen);
      eps_a = at::normal(0.0, 1.0, {N, A}, gen);
    }
    const auto out = actor->forward(io.Obs().reshape({N, D}), goal, eps_z, eps_a);
    EvalActions a;
    a.continuous = out.action;
    a.kl = out.kl;
    if (!torch::isfinite(a.continuous).all().item<bool>())
      throw RuntimeError("evaluation: the sac actor gives non-finite actions: its parameters are not finite, from a "
                         "damaged checkpoint or a diverged run");
    return a;
  };
  return EvaluateActor(shape, act, scenario, o);
}

}  // namespace infobot::agents
