// runner/checkpoint_tools.cpp — the commands that play a trained run's checkpoint: `infobot eval`,
// `infobot render --checkpoint` and `infobot heatmap` (declared in train_run.h).
#include <ATen/CPUGeneratorImpl.h>

#include <filesystem>

#include "agents/env_tensors.h"
#include "agents/threads.h"
#include "agents/trainer.h"
#include "core/error.h"
#include "core/json_reader.h"
#include "runner/checkpoint_play.h"
#include "runner/experiment.h"
#include "runner/heatmap.h"
#include "runner/render_run.h"
#include "runner/run_agent.h"
#include "runner/train_run.h"
#include "scenarios/vector_env.h"

namespace infobot::runner {

namespace fs = std::filesystem;

namespace {

void Describe(const std::string& checkpoint, const LoadedCheckpoint& l, const agents::EvalResult& r, std::ostream& out) {
  out << "checkpoint " << checkpoint << " (" << l.e.name << "/" << l.e.variant << ", seed " << l.seed << ", update "
      << l.agent->updates() << ", " << l.agent->env_steps() << " env steps)\n";
  out << "evaluated on " << l.scenario->info().name << " " << l.scenario->params().ToJson().dump() << ", " << r.episodes
      << " episodes, " << (l.options.greedy ? "greedy" : "sampling actions")
      << (l.greedy_from_run ? " (the run's evaluation.greedy; --greedy or --stochastic to change)" : "") << "\n";
  out << "  return " << r.mean_return << ", length " << r.mean_length << ", kl " << r.mean_kl;
  for (const auto& [name, v] : r.metrics) out << ", " << name << " " << v;
  for (const auto& [name, v] : r.filter_stats) out << ", " << name << " " << v;
  out << "\n";
}

}  // namespace

void EvalCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                    const std::vector<std::string>& params, int episodes, std::optional<bool> greedy,
                    std::ostream& out) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, episodes, greedy);
  const agents::EvalResult r = l.agent->Evaluate(l.scenario, l.options);
  Describe(checkpoint, l, r, out);
}

RenderResult RenderCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                              const std::vector<std::string>& params, bool greedy, RenderOptions options) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, 1, greedy);
  CheckPlayable(l, "render");
  if (options.out_dir.empty()) options.out_dir = (fs::path(checkpoint).parent_path().parent_path() / "render").string();
  PolicyActor actor(l, "checkpoint " + checkpoint + " (" + l.e.name + "/" + l.e.variant + ", " +
                           std::to_string(l.agent->env_steps()) + " env steps, " +
                           (greedy ? "greedy" : "sampling") + ")");
  options.actor = &actor;
  return RenderEpisodes(l.scenario, options);
}

ReplayResult ReplayCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                              const std::vector<std::string>& params, std::optional<bool> greedy,
                              ReplayOptions options) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, options.episodes, greedy);
  CheckPlayable(l, "replay");
  const fs::path run_dir = fs::absolute(checkpoint).lexically_normal().parent_path().parent_path();
  if (options.out_file.empty()) options.out_file = (run_dir / "replay.html").string();
  const std::string mode = l.options.greedy ? "greedy" : "sampling";
  PolicyActor actor(l, "checkpoint " + checkpoint + " (" + mode + (l.greedy_from_run ? ", the run's evaluation.greedy" : "") + ")");
  options.actor = &actor;
  options.header = {{"title", l.e.name + "/" + l.e.variant + ", seed " + std::to_string(l.seed)},
                    {"checkpoint", checkpoint},
                    {"env_steps", l.agent->env_steps()},
                    {"updates", l.agent->updates()},
                    {"scenario", l.scenario->info().name},
                    {"params", l.scenario->params().ToJson()},
                    {"greedy", l.options.greedy},
                    {"config", LoadJsonFile((run_dir / "config.json").string())}};
  return WriteReplay(l.scenario, options);
}

void HeatmapCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                       const std::vector<std::string>& params, int episodes, bool greedy, HeatmapOptions ho,
                       std::ostream& out) {
  LoadedCheckpoint l = LoadForEvaluation(checkpoint, scenario_target, params, episodes, greedy);
  Learner(l, "map");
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
  const agents::EvalResult r = l.agent->Evaluate(l.scenario, l.options);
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
