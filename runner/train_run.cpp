// runner/train_run.cpp — see train_run.h: one run's loop, top to bottom.
#include "runner/train_run.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "agents/kernels/gemm.h"
#include "agents/threads.h"
#include "core/error.h"
#include "runner/experiment.h"
#include "runner/run_agent.h"
#include "runner/run_files.h"
#include "runner/run_metrics.h"
#include "scenarios/vector_env.h"

namespace infobot::runner {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

// The schedules (log, evaluation, checkpoint) are crossings of multiples of env-step counts, so a
// resumed run hits the same points as an uninterrupted one.
bool Crossed(int64_t before, int64_t now, int64_t every) { return every > 0 && now / every > before / every; }

// The kernels' matmul backend as this process runs it (gemm.h MatmulDescription: library, version,
// the kernels it picked, e.g. libxsmm's JIT target), for a run whose config names one (learning
// agents with the mlp or cnn body, the ones the kernels serve): with the config and the commit it says what
// produced the run's numbers. Empty otherwise.
std::string MatmulUsed(const Experiment& e) {
  const Json& agent = e.resolved.contains("agent") ? e.resolved["agent"] : Json();
  if (!agent.is_object() || !agent.value("fast", false) || !agent.contains("matmul")) return "";
  if (agent.contains("network") && agent["network"].value("body", "mlp") == "gru") return "";  // no kernels run
  return agents::kernels::MatmulDescription(agents::kernels::ParseMatmul(agent["matmul"].get<std::string>()));
}

void WriteSummary(const std::string& dir, const std::string& status, int64_t steps, int64_t updates, double wall,
                  const Json& final_row, const std::string& matmul, const std::string& error = "") {
  Json s = {{"status", status}, {"env_steps", steps}, {"updates", updates}, {"wall_seconds", wall}};
  if (!matmul.empty()) s["matmul"] = matmul;
  Json fin = Json::object();
  for (auto it = final_row.begin(); it != final_row.end(); ++it) {
    if (it.key() == "wall_seconds" || it.key() == "sps" || it.value().is_null()) continue;
    fin[it.key()] = it.value();
  }
  s["final"] = fin;
  if (!error.empty()) s["error"] = error;
  WriteFileAtomic((fs::path(dir) / "summary.json").string(), s.dump(2) + "\n");
}

// The run folder's checkpoint pair: latest.pt (the agent) and latest.json (the run loop's
// counters and wall time at that point).
struct Checkpoints {
  explicit Checkpoints(const std::string& run_dir)
      : dir((fs::path(run_dir) / "checkpoints").string()),
        pt((fs::path(dir) / "latest.pt").string()),
        sidecar((fs::path(dir) / "latest.json").string()) {}
  std::string dir, pt, sidecar;

  void Save(const agents::Agent& agent, double wall) const {
    agent.SaveCheckpoint(pt);
    WriteFileAtomic(sidecar, Json{{"env_steps", agent.env_steps()}, {"updates", agent.updates()}, {"wall_seconds", wall}}
                                     .dump() +
                                 "\n");
  }
  // Loads latest.pt into `agent`; returns the update to cut the metrics files back to (-1: start
  // afresh, only when there is nothing to continue and no metrics row to lose) and sets
  // *wall_before. Without latest.json the checkpoint's own counters stand, and the wall time comes
  // from the last metrics row at or before its update.
  int64_t Resume(agents::Agent& agent, const std::string& run_dir, double* wall_before) const {
    const bool have_pt = fs::exists(pt), have_side = fs::exists(sidecar);
    if (!have_pt) {
      const int64_t rows = MetricsRows(run_dir);
      if (have_side || rows > 0)
        throw RuntimeError("--resume: " + run_dir + " has " + std::to_string(rows) + " metrics row(s)" +
                           (have_side ? " and " + sidecar : std::string()) + " but no checkpoint (" + pt +
                           ") to continue from; start the run over with --force (its rows are then dropped)");
      return -1;
    }
    agent.LoadCheckpoint(pt);
    if (!have_side) {
      *wall_before = WallSecondsAt(run_dir, agent.updates());
      std::cerr << "note: " << sidecar << " is missing; continuing from " << pt << " (update " << agent.updates()
                << "), with the wall time of the last metrics row at or before it\n";
      return agent.updates();
    }
    const Json side = ParseJson(ReadFile(sidecar), sidecar);
    if (!side.is_object() || !side.contains("updates") || !side["updates"].is_number_integer() ||
        side["updates"].get<int64_t>() < 0 || !side.contains("wall_seconds") || !side["wall_seconds"].is_number() ||
        !(side["wall_seconds"].get<double>() >= 0 && side["wall_seconds"].get<double>() < 1e12))
      throw RuntimeError(sidecar + ": expected {\"updates\": a count, \"wall_seconds\": a time >= 0, ...}; delete it to "
                         "continue from " + pt + " alone");
    const int64_t keep = side["updates"].get<int64_t>();
    *wall_before = side["wall_seconds"].get<double>();
    if (agent.updates() > keep) {
      // Killed between the two writes: latest.pt is complete (written atomically) and its rows are in
      // the metrics files; only the wall time of that point is lost, so the earlier one stands in.
      std::cerr << "note: " << pt << " holds update " << agent.updates() << ", newer than " << sidecar << " (update "
                << keep << "): continuing from the checkpoint, with the wall time of update " << keep << "\n";
      return agent.updates();
    }
    if (agent.updates() != keep)
      throw RuntimeError(sidecar + " says update " + std::to_string(keep) + " but " + pt + " holds update " +
                         std::to_string(agent.updates()) + "; start over with --force");
    return keep;
  }
};

// Evaluates the agent on every evaluation scenario into `row`; `grounding` gets the utterance
// grounding tables of the scenarios that have them.
void EvaluateAll(const Experiment& e, uint64_t seed, const agents::Agent& agent, const RunMetrics& metrics, Json* row,
                 std::string* grounding) {
  grounding->clear();
  for (size_t k = 0; k < e.eval_scenarios.size(); ++k) {
    const auto& es = e.eval_scenarios[k];
    EvalReport r;
    agents::EvalOptions o = EvalOptionsFor(e, es.scenario, SeedFor(seed, 7000 + k));
    if (AnalysesUtterances(e, es.scenario)) {
      r.utterances = comm::UtteranceCounts::For(es.scenario->info());
      o.on_actions = [&r](const scenarios::VectorEnv& env, const int64_t* discrete, int64_t components) {
        r.utterances.Count(env, discrete, components);
      };
    }
    r.result = agent.Evaluate(es.scenario, o);
    metrics.FromEval(k, r, row);
    if (!r.utterances.empty())
      *grounding += "## " + es.label + " (" + es.scenario->info().name + ", " + std::to_string(e.eval_episodes) +
                    " episodes at step " + std::to_string(agent.env_steps()) + ")\n\n" + r.utterances.GroundingTable() +
                    "\n";
  }
}

}  // namespace

int TrainRun(const std::string& run_dir, bool resume, const std::atomic<bool>* stop, std::ostream& progress) {
  agents::PinThreads();
  const std::string config = (fs::path(run_dir) / "config.json").string();
  const Experiment e = LoadExperimentFile(config);
  if (e.seeds.size() != 1) throw ConfigError(config + ":/seeds", "a run has exactly one seed");
  const uint64_t seed = e.seeds[0];
  const Checkpoints ckpt(run_dir);
  fs::create_directories(ckpt.dir);
  const RunLock lock(run_dir);  // released however this process ends: RunStatus sees a killed run
  const auto t0 = Clock::now();
  double wall_before = 0;
  auto wall = [&] { return wall_before + std::chrono::duration<double>(Clock::now() - t0).count(); };

  scenarios::VectorEnv env(e.scenario, e.num_envs, seed);
  const std::unique_ptr<agents::Agent> agent = MakeRunAgent(e, seed, env);
  const int64_t keep = resume ? ckpt.Resume(*agent, run_dir, &wall_before) : -1;
  const int64_t start_steps = agent->env_steps();
  const RunMetrics metrics(e);
  const std::string matmul = MatmulUsed(e);
  MetricsWriter writer(run_dir, metrics.columns(), keep);
  Json last_row = Json::object(), last_eval = Json::object();
  WriteSummary(run_dir, "running", agent->env_steps(), agent->updates(), wall(), last_row, matmul);
  std::string grounding;  // the last evaluation's grounding tables (grounding.md at the end)

  while (agent->env_steps() < e.env_steps) {
    const int64_t before = agent->env_steps();
    const agents::UpdateStats stats = agent->Update();
    const int64_t steps = agent->env_steps();
    const bool last = steps >= e.env_steps;
    const bool stopping = stop && stop->load() && !last;
    const bool do_eval = e.evaluates() && (last || Crossed(before, steps, e.eval_every));
    if (!(last || do_eval || Crossed(before, steps, e.log_every))) {
      if (stopping || Crossed(before, steps, e.checkpoint_every)) ckpt.Save(*agent, wall());
      if (stopping) {
        WriteSummary(run_dir, "interrupted", steps, agent->updates(), wall(), last_row, matmul);
        return 130;
      }
      continue;
    }
    // A stop that lands on a logging update still writes its row (and its evaluation) before the
    // checkpoint: the resumed run starts after this update, so its rows continue without a gap.
    // A metrics row: the update's columns, the evaluation's (empty between evaluations), the clock.
    Json row = Json::object();
    metrics.FromUpdate({stats, agents::Means(agent->episodes(), e.scenario->info().metric_names)}, &row);
    if (do_eval) {
      last_eval = Json::object();
      EvaluateAll(e, seed, *agent, metrics, &last_eval, &grounding);
    }
    for (auto it = last_eval.begin(); it != last_eval.end(); ++it) row[it.key()] = do_eval ? it.value() : Json();
    row["step"] = steps;
    row["update"] = agent->updates();
    row["wall_seconds"] = wall();
    const double secs = std::chrono::duration<double>(Clock::now() - t0).count();
    row["sps"] = secs > 0 ? static_cast<double>(steps - start_steps) / secs : 0.0;
    writer.Write(row);
    last_row = row;
    for (auto it = last_eval.begin(); it != last_eval.end(); ++it) last_row[it.key()] = it.value();
    progress << "P " << steps << " " << e.env_steps << " " << row["sps"].get<double>() << " "
             << (row["return"].is_number() ? row["return"].get<double>() : std::nan("")) << std::endl;
    if (stopping || last || Crossed(before, steps, e.checkpoint_every)) ckpt.Save(*agent, wall());
    if (stopping) {
      WriteSummary(run_dir, "interrupted", steps, agent->updates(), wall(), last_row, matmul);
      return 130;
    }
  }
  if (!grounding.empty())
    WriteFileAtomic((fs::path(run_dir) / "grounding.md").string(),
                    "# Grounding: each symbol's most frequent speaker label, P(label | symbol)\n\n" + grounding);
  WriteSummary(run_dir, "complete", agent->env_steps(), agent->updates(), wall(), last_row, matmul);
  return 0;
}

}  // namespace infobot::runner
