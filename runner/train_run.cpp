// runner/train_run.cpp — see train_run.h.
#include "runner/train_run.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <filesystem>

#include "agents/a2c.h"
#include "agents/explore/count.h"
#include "agents/explore/infobot.h"
#include "agents/evaluate.h"
#include "agents/fast_mlp.h"
#include "agents/ppo.h"
#include "agents/reinforce.h"
#include "agents/threads.h"
#include "comm/gate.h"
#include "core/error.h"
#include "runner/experiment.h"
#include "runner/heatmap.h"
#include "runner/random_policy.h"
#include "runner/render_run.h"
#include "runner/run_files.h"
#include "scenarios/vector_env.h"

namespace infobot::runner {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

bool Crossed(int64_t before, int64_t now, int64_t every) { return every > 0 && now / every > before / every; }

int MessageBlocks(const scenarios::ScenarioPtr& s) { return s->info().agents[0].message_blocks; }

// Communication statistics are measured where there are messages and a habit to compare with.
bool MeasuresComm(const Experiment& e, const scenarios::ScenarioPtr& s) {
  return e.agent.algorithm != "random" && MessageBlocks(s) > 0;
}

// The evaluation's goal filter: the gate itself, or a measuring one (tau 0, nothing withheld).
std::shared_ptr<agents::GoalFilter> EvalFilter(const Experiment& e, const scenarios::ScenarioPtr& s) {
  if (!MeasuresComm(e, s)) return nullptr;
  if (e.agent.comm.mode == "gate") return std::make_shared<comm::MessageGate>(MessageBlocks(s), e.agent.comm.tau);
  return std::make_shared<comm::MessageGate>(MessageBlocks(s), 0.0, /*filter=*/false);
}

bool AnalysesUtterances(const Experiment& e, const scenarios::ScenarioPtr& s) {
  if (e.agent.algorithm == "random" || s->info().label_names.empty()) return false;
  for (const auto& a : s->info().agents)
    if (a.utterance_component >= 0) return true;
  return false;
}

void WithholdAll(scenarios::VectorEnv& env) {
  const size_t a = static_cast<size_t>(env.info().num_agents());
  std::fill(env.delivery(), env.delivery() + env.num_envs() * a * a, 0);
}

std::vector<std::string> Columns(const Experiment& e) {
  std::vector<std::string> c = {"step", "update", "wall_seconds", "sps", "episodes", "return", "length"};
  for (const auto& m : e.scenario->info().metric_names) c.push_back(m);
  const bool learner = e.agent.algorithm != "random";
  if (learner)
    for (const char* m : {"policy_loss", "value_loss", "entropy", "kl", "bonus"}) c.push_back(m);
  if (e.agent.comm.mode == "gate")
    for (const char* m : {"comm_rate", "message_kl"}) c.push_back(m);
  if (e.agent.comm.signal_coef > 0) c.push_back("utterance_info");
  if (e.agent.comm.predict_goal > 0)
    for (const char* m : {"goal_prediction", "goal_accuracy"}) c.push_back(m);
  for (const auto& es : e.eval_scenarios) {
    const std::string p = "eval/" + es.label + "/";
    c.push_back(p + "return");
    c.push_back(p + "length");
    if (learner) c.push_back(p + "kl");
    if (MeasuresComm(e, es.scenario)) {
      c.push_back(p + "comm_rate");
      c.push_back(p + "message_kl");
    }
    if (AnalysesUtterances(e, es.scenario)) {
      c.push_back(p + "utterance_entropy");
      for (const auto& l : es.scenario->info().label_names) c.push_back(p + "mi_" + l);
    }
    for (const auto& m : es.scenario->info().metric_names) c.push_back(p + m);
  }
  return c;
}

std::unique_ptr<agents::Trainer> MakeTrainer(const Experiment& e, uint64_t seed, scenarios::VectorEnv& env) {
  agents::fast::SetEnabled(e.agent.fast);  // one run per process: the setting is the run's
  if (e.agent.comm.mode == "off") WithholdAll(env);  // before the trainer's first Reset
  agents::EnvTensors io(env);
  torch::manual_seed(seed);
  agents::Policy policy(io.shape(), e.agent.network);
  std::unique_ptr<agents::Trainer> t;
  if (e.agent.algorithm == "a2c") {
    agents::A2COptions o = e.agent.a2c;
    o.common.seed = seed;
    t = std::make_unique<agents::A2C>(env, policy, o);
  } else if (e.agent.algorithm == "ppo") {
    agents::PPOOptions o = e.agent.ppo;
    o.common.seed = seed;
    t = std::make_unique<agents::PPO>(env, policy, o);
  } else {
    agents::ReinforceOptions o = e.agent.reinforce;
    o.common.seed = seed;
    t = std::make_unique<agents::Reinforce>(env, policy, o);
  }
  if (e.agent.comm.mode == "gate")
    t->SetGoalFilter(std::make_shared<comm::MessageGate>(MessageBlocks(e.scenario), e.agent.comm.tau));
  if (e.agent.comm.signal_coef > 0) t->SetSignalling(e.agent.comm.signal_coef);
  if (e.agent.comm.differentiable) t->SetDifferentiableMessages(true);
  if (e.agent.comm.predict_goal > 0) t->SetGoalPrediction(e.agent.comm.predict_goal);
  const auto& b = e.agent.bonus;
  if (b.type == "count") t->SetBonus(std::make_shared<agents::CountBonus>(b.beta));
  if (b.type == "infobot") t->SetBonus(agents::InfoBotBonus::FromCheckpoint(b.checkpoint, io.shape(), b.beta));
  return t;
}

// Mean return, length and metrics of `episodes` random-policy episodes (the random algorithm's
// evaluation), seeded like agents::Evaluate.
void RandomEvaluate(const scenarios::ScenarioPtr& s, int episodes, uint64_t seed, const std::string& prefix, Json* row) {
  const int B = std::min(episodes, 16);
  scenarios::VectorEnv env(s, B, seed, 1000000);
  RandomPolicy policy(s->info(), SeedFor(seed, 77));
  const size_t M = s->info().metric_names.size();
  std::vector<double> sums(M, 0.0);
  std::vector<int> target(B), count(B, 0);
  for (int i = 0; i < B; ++i) target[i] = (episodes + i) / B;
  double ret = 0, len = 0;
  int n = 0;
  env.Reset();
  while (n < episodes) {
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
  (*row)[prefix + "return"] = ret / n;
  (*row)[prefix + "length"] = len / n;
  for (size_t m = 0; m < M; ++m) (*row)[prefix + s->info().metric_names[m]] = sums[m] / n;
}

void WriteSummary(const std::string& dir, const std::string& status, int64_t steps, int64_t updates, double wall,
                  const Json& final_row, const std::string& error = "") {
  Json s = {{"status", status}, {"env_steps", steps}, {"updates", updates}, {"wall_seconds", wall}};
  Json fin = Json::object();
  for (auto it = final_row.begin(); it != final_row.end(); ++it) {
    if (it.key() == "wall_seconds" || it.key() == "sps" || it.value().is_null()) continue;
    fin[it.key()] = it.value();
  }
  s["final"] = fin;
  if (!error.empty()) s["error"] = error;
  WriteFileAtomic((fs::path(dir) / "summary.json").string(), s.dump(2) + "\n");
}

}  // namespace

int TrainRun(const std::string& run_dir, bool resume, const std::atomic<bool>* stop, std::ostream& progress) {
  agents::PinThreads();
  const std::string config = (fs::path(run_dir) / "config.json").string();
  const Experiment e = LoadExperimentFile(config);
  if (e.seeds.size() != 1) throw ConfigError(config + ":/seeds", "a run has exactly one seed");
  const uint64_t seed = e.seeds[0];
  const std::string ckpt_dir = (fs::path(run_dir) / "checkpoints").string();
  const std::string ckpt = (fs::path(ckpt_dir) / "latest.pt").string(), sidecar = (fs::path(ckpt_dir) / "latest.json").string();
  fs::create_directories(ckpt_dir);
  const auto t0 = Clock::now();
  const std::vector<std::string> columns = Columns(e);
  const bool learner = e.agent.algorithm != "random";

  int64_t steps = 0, updates = 0;
  double wall_before = 0;
  Json last_row = Json::object(), last_eval = Json::object();
  auto wall = [&] { return wall_before + std::chrono::duration<double>(Clock::now() - t0).count(); };
  int64_t start_steps = 0;

  std::unique_ptr<scenarios::VectorEnv> env = std::make_unique<scenarios::VectorEnv>(e.scenario, e.num_envs, seed);
  std::unique_ptr<agents::Trainer> trainer;
  std::unique_ptr<RandomPolicy> random;
  int64_t keep = -1;
  if (learner) {
    trainer = MakeTrainer(e, seed, *env);
    if (resume && fs::exists(ckpt) && fs::exists(sidecar)) {
      trainer->LoadCheckpoint(ckpt);
      const Json side = ParseJson(ReadFile(sidecar), sidecar);
      keep = side.at("updates").get<int64_t>();
      wall_before = side.at("wall_seconds").get<double>();
      if (trainer->updates() != keep)
        throw RuntimeError(sidecar + " says update " + std::to_string(keep) + " but " + ckpt + " holds update " +
                           std::to_string(trainer->updates()) + "; start over with --force");
      steps = trainer->env_steps();
      updates = trainer->updates();
      start_steps = steps;
    }
  } else {
    random = std::make_unique<RandomPolicy>(e.scenario->info(), SeedFor(seed, 1u << 30));
    if (e.agent.comm.mode == "off") WithholdAll(*env);
    env->Reset();
  }
  MetricsWriter metrics(run_dir, columns, keep);
  WriteSummary(run_dir, "running", steps, updates, wall(), last_row);

  std::deque<agents::EpisodeRecord> random_log;  // the random algorithm's episode window
  int64_t random_episodes = 0;
  const size_t M = e.scenario->info().metric_names.size();

  std::string grounding;  // the last evaluation's grounding tables (grounding.md at the end)
  auto evaluate = [&](Json* row) {
    grounding.clear();
    for (size_t k = 0; k < e.eval_scenarios.size(); ++k) {
      const auto& es = e.eval_scenarios[k];
      const std::string prefix = "eval/" + es.label + "/";
      const uint64_t eval_seed = SeedFor(seed, 7000 + k);
      if (!learner) {
        RandomEvaluate(es.scenario, e.eval_episodes, eval_seed, prefix, row);
        continue;
      }
      agents::EvalOptions o;
      o.episodes = e.eval_episodes;
      o.greedy = e.eval_greedy;
      o.seed = eval_seed;
      o.withhold_messages = e.agent.comm.mode == "off";
      o.filter = EvalFilter(e, es.scenario);
      const agents::EvalResult r = agents::Evaluate(trainer->policy(), es.scenario, o);
      (*row)[prefix + "return"] = r.mean_return;
      (*row)[prefix + "length"] = r.mean_length;
      (*row)[prefix + "kl"] = r.mean_kl;
      for (const auto& [name, v] : r.metrics) (*row)[prefix + name] = v;
      for (const auto& [name, v] : r.filter_stats) (*row)[prefix + name] = v;
      if (!r.utterances.empty()) {
        (*row)[prefix + "utterance_entropy"] = r.utterances.Entropy();
        for (size_t l = 0; l < r.utterances.label_names.size(); ++l)
          (*row)[prefix + "mi_" + r.utterances.label_names[l]] = r.utterances.MutualInformation(l);
        grounding += "## " + es.label + " (" + es.scenario->info().name + ", " + std::to_string(e.eval_episodes) +
                     " episodes at step " + std::to_string(steps) + ")\n\n" + r.utterances.GroundingTable() + "\n";
      }
    }
  };
  auto checkpoint = [&] {
    if (!learner) return;
    trainer->SaveCheckpoint(ckpt);
    WriteFileAtomic(sidecar, Json{{"env_steps", steps}, {"updates", updates}, {"wall_seconds", wall()}}.dump() + "\n");
  };

  while (steps < e.env_steps) {
    Json row = Json::object();
    const int64_t before = steps;
    if (learner) {
      const agents::UpdateStats st = trainer->Update();
      steps = trainer->env_steps();
      updates = trainer->updates();
      row["episodes"] = st.episodes;
      if (st.episodes > 0) {
        row["return"] = st.mean_return;
        row["length"] = st.mean_length;
        for (const auto& [name, v] : st.episode_metrics) row[name] = v;
      }
      row["policy_loss"] = st.policy_loss;
      row["value_loss"] = st.value_loss;
      row["entropy"] = st.entropy;
      row["kl"] = st.kl;
      row["bonus"] = st.bonus;
      for (const auto& [name, v] : st.filter_stats) row[name] = v;
    } else {
      random->Act(*env);
      env->Step();
      steps += e.num_envs;
      ++updates;
      for (int i = 0; i < e.num_envs; ++i) {
        if (!env->episode_done()[i]) continue;
        agents::EpisodeRecord rec;
        rec.ret = env->episode_return()[i];
        rec.length = env->episode_length()[i];
        rec.metrics.assign(env->episode_metrics() + i * M, env->episode_metrics() + (i + 1) * M);
        random_log.push_back(rec);
        if (random_log.size() > 100) random_log.pop_front();
        ++random_episodes;
      }
    }
    const bool last = steps >= e.env_steps;
    if (stop && stop->load() && !last) {
      checkpoint();
      WriteSummary(run_dir, "interrupted", steps, updates, wall(), last_row);
      return 130;
    }
    const bool do_eval = e.evaluates() && (last || Crossed(before, steps, e.eval_every));
    if (!(last || do_eval || Crossed(before, steps, e.log_every))) {
      if (Crossed(before, steps, e.checkpoint_every)) checkpoint();
      continue;
    }
    if (!learner) {  // the random algorithm's window statistics, at log points only
      row["episodes"] = random_episodes;
      if (!random_log.empty()) {
        double r = 0, l = 0;
        std::vector<double> m(M, 0.0);
        for (const auto& rec : random_log) {
          r += rec.ret;
          l += rec.length;
          for (size_t k = 0; k < M; ++k) m[k] += rec.metrics[k];
        }
        const double n = static_cast<double>(random_log.size());
        row["return"] = r / n;
        row["length"] = l / n;
        for (size_t k = 0; k < M; ++k) row[e.scenario->info().metric_names[k]] = m[k] / n;
      }
    }
    if (do_eval) {
      last_eval = Json::object();
      evaluate(&last_eval);
    }
    for (auto it = last_eval.begin(); it != last_eval.end(); ++it) row[it.key()] = do_eval ? it.value() : Json();
    row["step"] = steps;
    row["update"] = updates;
    row["wall_seconds"] = wall();
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    row["sps"] = secs > 0 ? static_cast<double>(steps - start_steps) / secs : 0.0;
    metrics.Write(row);
    last_row = row;
    for (auto it = last_eval.begin(); it != last_eval.end(); ++it) last_row[it.key()] = it.value();
    progress << "P " << steps << " " << e.env_steps << " " << row["sps"].get<double>() << " "
             << (row.contains("return") ? row["return"].get<double>() : std::nan("")) << std::endl;
    if (last || Crossed(before, steps, e.checkpoint_every)) checkpoint();
  }
  if (!grounding.empty())
    WriteFileAtomic((fs::path(run_dir) / "grounding.md").string(),
                    "# Grounding: each symbol's most frequent speaker label, P(label | symbol)\n\n" + grounding);
  WriteSummary(run_dir, "complete", steps, updates, wall(), last_row);
  return 0;
}

namespace {

// A trained run around `checkpoint`, and the scenario to play it on: its own (with `params`
// overrides) or `scenario_target`.
struct LoadedCheckpoint {
  Experiment e;
  uint64_t seed = 0;
  std::unique_ptr<scenarios::VectorEnv> env;  // the trainer's (kept alive for it)
  std::unique_ptr<agents::Trainer> trainer;
  scenarios::ScenarioPtr scenario;
  agents::EvalOptions options;
};

LoadedCheckpoint LoadForEvaluation(const std::string& checkpoint, const std::string& scenario_target,
                                   const std::vector<std::string>& params, int episodes, bool greedy) {
  agents::PinThreads();
  if (!fs::exists(checkpoint)) throw RuntimeError("no checkpoint at " + checkpoint);
  const fs::path run_dir = fs::path(checkpoint).parent_path().parent_path();
  const std::string config = (run_dir / "config.json").string();
  if (!fs::exists(config))
    throw RuntimeError("no " + config + " next to the checkpoint (expected <run>/checkpoints/<file>.pt)");
  LoadedCheckpoint l;
  agents::fast::SetEnabled(LoadExperimentFile(config).agent.fast);
  l.e = LoadExperimentFile(config);
  const Experiment& e = l.e;
  if (e.agent.algorithm == "random") throw RuntimeError(config + ": a random run has no checkpoint to evaluate");
  l.seed = e.seeds[0];
  l.env = std::make_unique<scenarios::VectorEnv>(e.scenario, e.num_envs, l.seed);
  l.trainer = MakeTrainer(e, l.seed, *l.env);
  l.trainer->LoadCheckpoint(checkpoint);
  if (scenario_target.empty()) {
    Json spec = {{"name", e.scenario->info().name}, {"params", e.scenario->params().ToJson()}};
    for (const std::string& kv : params) {
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0) throw ConfigError("--param", "expected name=value, got '" + kv + "'");
      Json v = Json::parse(kv.substr(eq + 1), nullptr, false);
      if (v.is_discarded()) v = kv.substr(eq + 1);
      spec["params"][kv.substr(0, eq)] = v;
    }
    l.scenario = scenarios::MakeScenario(spec, "/scenario");
  } else {
    l.scenario = ScenarioFromTarget(scenario_target, params);
  }
  l.options.episodes = episodes;
  l.options.greedy = greedy;
  l.options.seed = SeedFor(l.seed, 9000);
  l.options.withhold_messages = e.agent.comm.mode == "off";
  l.options.filter = EvalFilter(e, l.scenario);
  return l;
}

void Describe(const std::string& checkpoint, const LoadedCheckpoint& l, const agents::EvalResult& r, std::ostream& out) {
  out << "checkpoint " << checkpoint << " (" << l.e.name << "/" << l.e.variant << ", seed " << l.seed << ", update "
      << l.trainer->updates() << ", " << l.trainer->env_steps() << " env steps)\n";
  out << "evaluated on " << l.scenario->info().name << " " << l.scenario->params().ToJson().dump() << ", " << r.episodes
      << " episodes, " << (l.options.greedy ? "greedy" : "stochastic") << "\n";
  out << "  return " << r.mean_return << ", length " << r.mean_length << ", kl " << r.mean_kl;
  for (const auto& [name, v] : r.metrics) out << ", " << name << " " << v;
  for (const auto& [name, v] : r.filter_stats) out << ", " << name << " " << v;
  out << "\n";
}

}  // namespace

void EvalCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                    const std::vector<std::string>& params, int episodes, bool greedy, std::ostream& out) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, episodes, greedy);
  const agents::EvalResult r = agents::Evaluate(l.trainer->policy(), l.scenario, l.options);
  Describe(checkpoint, l, r, out);
}

namespace {

// A trained policy choosing the actions of one instance (all its agents, one row each), for
// `infobot render --checkpoint`.
class PolicyActor : public ActionSource {
 public:
  PolicyActor(const LoadedCheckpoint& l, std::string name)
      : policy_(l.trainer->policy()), info_(l.scenario->info()), greedy_(l.options.greedy),
        filter_(l.options.filter), name_(std::move(name)),
        gen_(at::detail::createCPUGenerator(SeedFor(l.options.seed, 78))) {
    const auto& a = info_.agents[0];
    shape_.push_back(info_.num_agents());
    for (int d : a.observation.shape()) shape_.push_back(d);
    if (l.options.withhold_messages) delivery_.assign(static_cast<size_t>(info_.num_agents()) * info_.num_agents(), 0);
  }
  void EpisodeStart() override {
    if (policy_->recurrent()) hidden_ = torch::zeros({info_.num_agents(), policy_->hidden_size()});
  }
  void Act(const float* obs, const float* goal, int32_t* discrete, float* continuous) override {
    torch::NoGradGuard no_grad;
    const int A = info_.num_agents(), G = info_.agents[0].goal.size();
    const auto o = torch::from_blob(const_cast<float*>(obs), shape_).clone();
    auto g = torch::from_blob(const_cast<float*>(goal), {A, G}).clone();
    if (filter_) g = filter_->Apply(*policy_, o, g, hidden_);
    torch::Tensor eps;
    if (!greedy_ && policy_->has_bottleneck()) eps = at::normal(0.0, 1.0, {A, policy_->z_dim()}, gen_);
    auto out = policy_->Infer(o, g, hidden_, eps, /*with_value=*/false);
    if (policy_->recurrent()) hidden_ = out.hidden;
    torch::Tensor d, c;
    if (greedy_)
      out.dist.Mode(&d, &c);
    else
      out.dist.Sample(gen_, &d, &c);
    for (int a = 0; a < A; ++a) {
      const int nd = info_.agents[a].discrete_actions.size(), nc = info_.agents[a].continuous_actions.size();
      for (int k = 0; k < nd; ++k) discrete[info_.discrete_offset(a) + k] = static_cast<int32_t>(d[a][k].item<int64_t>());
      for (int k = 0; k < nc; ++k) continuous[info_.continuous_offset(a) + k] = c[a][k].item<float>();
    }
  }
  const uint8_t* Delivery() const override { return delivery_.empty() ? nullptr : delivery_.data(); }
  std::string Name() const override { return name_; }

 private:
  agents::Policy policy_;
  const scenarios::ScenarioInfo& info_;
  bool greedy_;
  std::shared_ptr<agents::GoalFilter> filter_;
  std::string name_;
  at::Generator gen_;
  std::vector<int64_t> shape_;
  std::vector<uint8_t> delivery_;
  torch::Tensor hidden_;
};

}  // namespace

RenderResult RenderCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                              const std::vector<std::string>& params, bool greedy, RenderOptions options) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, 1, greedy);
  // The same spaces as the policy's, or a clear error (as evaluation gives).
  scenarios::VectorEnv probe(l.scenario, 1, 0);
  agents::EnvTensors io(probe);
  if (io.shape().ToJson() != l.trainer->policy()->shape().ToJson())
    throw RuntimeError("cannot play this checkpoint on " + l.scenario->info().name + ": its spaces " +
                       io.shape().ToJson().dump() + " differ from the policy's " +
                       l.trainer->policy()->shape().ToJson().dump());
  if (options.out_dir.empty()) options.out_dir = (fs::path(checkpoint).parent_path().parent_path() / "render").string();
  PolicyActor actor(l, "checkpoint " + checkpoint + " (" + l.e.name + "/" + l.e.variant + ", " +
                           std::to_string(l.trainer->env_steps()) + " env steps, " +
                           (greedy ? "greedy" : "sampling") + ")");
  options.actor = &actor;
  return RenderEpisodes(l.scenario, options);
}

void HeatmapCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                       const std::vector<std::string>& params, int episodes, bool greedy, HeatmapOptions ho,
                       std::ostream& out) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, episodes, greedy);
  if (ho.out_dir.empty()) ho.out_dir = (fs::path(checkpoint).parent_path().parent_path() / "heatmap").string();
  {
    auto probe = l.scenario->MakeEnv(0);
    int x = 0, y = 0;
    std::vector<float> obs(l.scenario->info().obs_size()), goal(l.scenario->info().goal_size()),
        metrics(l.scenario->info().metric_names.size());
    scenarios::EnvIO io;
    io.obs = obs.data(), io.goal = goal.data(), io.metrics = metrics.data();
    probe->Reset(io);
    if (!probe->AgentCell(0, &x, &y))
      throw ConfigError("CHECKPOINT", l.scenario->info().name +
                                          " is not a cell world (no Env::AgentCell): heatmaps are for the grid scenarios");
  }
  PrepareHeatmapDir(ho);
  CellStats all, first;
  std::vector<uint8_t> first_level;
  l.options.observe = [&](int instance, int episode, const scenarios::Env& env, const float* kl) {
    all.Add(env, kl[0]);
    if (instance != 0 || episode != 0) return;
    if (first_level.empty()) {
      scenarios::StateWriter w;
      env.SaveState(w);
      first_level = std::move(w.bytes);
    }
    first.Add(env, kl[0]);
  };
  const agents::EvalResult r = agents::Evaluate(l.trainer->policy(), l.scenario, l.options);
  Describe(checkpoint, l, r, out);
  auto level = l.scenario->MakeEnv(0);
  scenarios::StateReader reader(first_level.data(), first_level.size());
  level->LoadState(reader);
  const auto files = WriteHeatmap(*level, all, first, ho);
  out << "KL by kind of cell (" << all.steps() << " agent-steps):\n" << all.ByLabelMarkdown();
  out << "wrote";
  for (const auto& f : files) out << " " << f;
  out << "\n";
}

}  // namespace infobot::runner
