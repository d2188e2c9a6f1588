// runner/main.cpp — the `infobot` command line (CLI11).
//
//   infobot list [--names]           every registered scenario with its parameter table
//   infobot validate FILE            check an experiment file; print each variant's resolved config
//   infobot run FILE [...]           run the experiment: variants x seeds, in parallel, with report
//   infobot eval CHECKPOINT [...]    evaluate a trained checkpoint (on its scenario or another)
//   infobot render TARGET [...]      PNG frames and a GIF of episodes (scenario name or JSON file;
//                                    --checkpoint plays a trained policy)
//   infobot heatmap CHECKPOINT [...] decision-state maps of a trained grid agent (KL and visits per cell)
//   infobot report EXPERIMENT_DIR    the comparison table (Markdown, CSV) and learning curves
//   infobot train RUN_DIR [--resume] one run (what `run` starts per job; usable by hand)
//
// Exit status: 0 success, 2 a config or usage error (one line on stderr naming the JSON path or
// the option), 1 a runtime fault, 130 interrupted (Ctrl-C; resume with --resume).
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <climits>
#include <filesystem>
#include <iostream>
#include <thread>

#include "core/error.h"
#include "runner/experiment.h"
#include "runner/launcher.h"
#include "runner/render_run.h"
#include "runner/report.h"
#include "runner/run_files.h"
#include "runner/train_run.h"
#include "scenarios/scenario.h"

#ifndef INFOBOT_SOURCE_DIR
#define INFOBOT_SOURCE_DIR "."
#endif

namespace {

std::atomic<bool> g_stop{false};
void OnStop(int) { g_stop = true; }

void ListScenarios(bool names_only) {
  const auto& reg = infobot::scenarios::Registry::Get();
  for (const auto& name : reg.Names()) {
    if (names_only) {
      std::cout << name << "\n";
      continue;
    }
    const auto* e = reg.Find(name);
    std::cout << name << " — " << e->doc << "\n" << e->params.Format("    ") << "\n";
  }
}

std::string SelfExe(const char* argv0) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) return std::string(buf, static_cast<size_t>(n));
  return argv0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"infobot: information-bottleneck RL scenarios and experiments"};
  app.require_subcommand(1);

  auto* list = app.add_subcommand("list", "print every registered scenario with its parameter table");
  bool names_only = false;
  list->add_flag("--names", names_only, "print the names only");

  auto* validate = app.add_subcommand("validate", "check an experiment file and print its resolved config");
  std::string validate_file;
  std::vector<std::string> validate_set;
  validate->add_option("FILE", validate_file, "experiment JSON file")->required();
  validate->add_option("--set", validate_set, "override path=value (e.g. agent.options.lr=0.001), repeatable");

  auto* run = app.add_subcommand("run", "run an experiment: every variant x seed, in parallel, then the report");
  std::string run_file;
  infobot::runner::LaunchOptions lo;
  run->add_option("FILE", run_file, "experiment JSON file")->required();
  run->add_option("--variant", lo.plan.variants, "run only this variant (repeatable)");
  run->add_option("--seeds", lo.plan.seeds, "run seeds 0..N-1 instead of the file's seeds")
      ->check(CLI::Range(int64_t{1}, int64_t{1000}));
  run->add_option("--jobs,-j", lo.jobs, "runs at a time (default: the number of cores)")->check(CLI::Range(1, 256));
  run->add_flag("--resume", lo.resume, "skip complete runs, continue the others from their last checkpoint");
  run->add_flag("--force", lo.force, "delete this experiment's existing run folders and start over");
  run->add_option("--out", lo.out, "output folder (replaces the file's \"output\", default runs)");
  run->add_option("--set", lo.plan.set, "override path=value (e.g. budget.env_steps=50000), repeatable");

  auto* train = app.add_subcommand("train", "run one prepared run folder (what `run` starts for each job)");
  std::string train_dir;
  bool train_resume = false;
  train->add_option("RUN_DIR", train_dir, "runs/<experiment>/<variant>/seed-<k> holding config.json")->required();
  train->add_flag("--resume", train_resume, "continue from checkpoints/latest.pt when it exists");

  auto* eval = app.add_subcommand("eval", "evaluate a checkpoint on its scenario or another");
  std::string eval_ckpt, eval_scenario;
  std::vector<std::string> eval_params;
  int eval_episodes = 100;
  bool eval_stochastic = false;
  eval->add_option("CHECKPOINT", eval_ckpt, "runs/.../checkpoints/latest.pt")->required();
  eval->add_option("--scenario", eval_scenario, "a scenario name or JSON file (default: the run's own scenario)");
  eval->add_option("--param,-p", eval_params, "scenario parameter override name=value (repeatable)");
  eval->add_option("--episodes", eval_episodes, "episodes")->check(CLI::Range(1, 1000000));
  eval->add_flag("--stochastic", eval_stochastic, "sample actions (default: greedy, the bottleneck's mean)");

  auto* render = app.add_subcommand("render", "write PNG frames and an animated GIF of episodes (random or trained policy)");
  std::string render_target, render_ckpt;
  std::vector<std::string> render_params;
  infobot::runner::RenderOptions ro;
  bool no_png = false, render_greedy = false;
  int64_t render_seed = 0;
  render->add_option("TARGET", render_target,
                     "a scenario name (infobot list) or an experiment/scenario JSON file; with --checkpoint, "
                     "optional (default: the run's scenario)");
  render->add_option("--checkpoint", render_ckpt, "play this trained policy (runs/.../checkpoints/latest.pt) instead "
                                                  "of the random one");
  render->add_flag("--greedy", render_greedy, "with --checkpoint: mode actions and the bottleneck's mean");
  render->add_option("--param,-p", render_params, "scenario parameter override name=value (repeatable)");
  render->add_option("--out", ro.out_dir, "output folder (default renders/<scenario>)");
  render->add_option("--seed", render_seed, "seed (the episode instance 0 of a run with this seed starts with)")
      ->check(CLI::NonNegativeNumber);
  render->add_option("--episodes", ro.episodes, "episodes to play")->check(CLI::Range(1, 100));
  render->add_option("--max-frames", ro.max_frames, "stop after this many frames (0: no limit)")
      ->check(CLI::Range(0, 100000));
  render->add_option("--size", ro.size, "image side in pixels")->check(CLI::Range(64, 4096));
  render->add_option("--frame-ms", ro.frame_ms, "GIF delay per frame in milliseconds")->check(CLI::Range(10, 10000));
  render->add_flag("--no-png", no_png, "write the GIF only");
  render->add_flag("--force", ro.force, "overwrite an earlier render in the output folder");

  auto* heatmap = app.add_subcommand("heatmap", "per-cell mean KL and visits of a trained agent on a grid scenario");
  std::string heat_ckpt, heat_scenario;
  std::vector<std::string> heat_params;
  int heat_episodes = 200;
  bool heat_greedy = false;
  infobot::runner::HeatmapOptions ho;
  heatmap->add_option("CHECKPOINT", heat_ckpt, "runs/.../checkpoints/latest.pt")->required();
  heatmap->add_option("--scenario", heat_scenario, "a scenario name or JSON file (default: the run's own scenario)");
  heatmap->add_option("--param,-p", heat_params, "scenario parameter override name=value (repeatable)");
  heatmap->add_option("--episodes", heat_episodes, "episodes")->check(CLI::Range(1, 1000000));
  heatmap->add_flag("--greedy", heat_greedy, "mode actions and the bottleneck's mean (default: sample, as in training)");
  heatmap->add_option("--out", ho.out_dir, "output folder (default <run>/heatmap)");
  heatmap->add_option("--size", ho.size, "image side in pixels")->check(CLI::Range(64, 4096));
  heatmap->add_flag("--force", ho.force, "overwrite an earlier heatmap in the output folder");

  auto* report = app.add_subcommand("report", "write the comparison table (report.md, report.csv) and plots");
  std::string report_dir;
  report->add_option("EXPERIMENT_DIR", report_dir, "runs/<experiment>")->required();

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "infobot: error: " << e.what() << " (see infobot --help)\n";
    return 2;
  }

  const std::string plot_script = std::string(INFOBOT_SOURCE_DIR) + "/scripts/plot";
  try {
    if (*list) {
      ListScenarios(names_only);
    } else if (*validate) {
      infobot::runner::PlanOptions po;
      po.set = validate_set;
      const auto plan = infobot::runner::LoadPlanFile(validate_file, po);
      if (plan.variants.size() == 1) {
        std::cout << plan.variants[0].resolved.dump(2) << "\n";
      } else {
        infobot::Json all = infobot::Json::object();
        for (const auto& v : plan.variants) all[v.variant] = v.resolved;
        std::cout << all.dump(2) << "\n";
      }
      std::cerr << validate_file << ": ok (" << plan.variants.size() << " variant(s))\n";
    } else if (*run) {
      lo.self_exe = SelfExe(argv[0]);
      lo.plot_script = plot_script;
      return infobot::runner::LaunchExperiment(run_file, lo, std::cout);
    } else if (*train) {
      struct sigaction sa = {};
      sa.sa_handler = OnStop;
      sigemptyset(&sa.sa_mask);
      sigaction(SIGINT, &sa, nullptr);
      sigaction(SIGTERM, &sa, nullptr);
      try {
        return infobot::runner::TrainRun(train_dir, train_resume, &g_stop, std::cout);
      } catch (const std::exception& e) {
        // Leave the reason in the run's summary too (the launcher shows the log's last line).
        std::cerr << "infobot: error: " << e.what() << "\n";
        try {
          infobot::runner::WriteFileAtomic(train_dir + "/summary.json",
                                           infobot::Json{{"status", "failed"}, {"error", e.what()}}.dump(2) + "\n");
        } catch (...) {
        }
        return dynamic_cast<const infobot::ConfigError*>(&e) ? 2 : 1;
      }
    } else if (*eval) {
      infobot::runner::EvalCheckpoint(eval_ckpt, eval_scenario, eval_params, eval_episodes, !eval_stochastic, std::cout);
    } else if (*heatmap) {
      infobot::runner::HeatmapCheckpoint(heat_ckpt, heat_scenario, heat_params, heat_episodes, heat_greedy, ho,
                                         std::cout);
    } else if (*report) {
      const auto r = infobot::runner::WriteReport(report_dir);
      std::cout << r.markdown << "\nwrote " << r.markdown_path << " and " << r.csv_path << "\n";
      std::cout.flush();
      const std::string cmd = "/usr/bin/python3 '" + plot_script + "' '" + report_dir + "'";
      if (std::system(cmd.c_str()) != 0)
        std::cerr << "infobot: plots skipped (scripts/plot needs Debian's python3-matplotlib: scripts/setup installs it)\n";
    } else if (*render) {
      ro.seed = static_cast<uint64_t>(render_seed);
      ro.pngs = !no_png;
      infobot::runner::RenderResult r;
      if (!render_ckpt.empty()) {
        r = infobot::runner::RenderCheckpoint(render_ckpt, render_target, render_params, render_greedy, ro);
      } else {
        if (render_target.empty()) throw infobot::ConfigError("TARGET", "name a scenario or a JSON file (or pass --checkpoint)");
        if (render_greedy) throw infobot::ConfigError("--greedy", "only with --checkpoint (the random policy has no mode)");
        const auto scenario = infobot::runner::ScenarioFromTarget(render_target, render_params);
        if (ro.out_dir.empty()) {
          std::string name = scenario->info().name;
          for (char& c : name)
            if (c == '/') c = '_';
          ro.out_dir = "renders/" + name;
        }
        r = infobot::runner::RenderEpisodes(scenario, ro);
      }
      std::cout << "wrote " << r.gif << " (" << r.frames << " frames, " << r.actor << ")";
      if (!r.pngs.empty())
        std::cout << " and " << r.pngs.size() << " PNG frames in " << std::filesystem::path(r.gif).parent_path().string();
      std::cout << "\n";
      for (size_t e = 0; e < r.returns.size(); ++e)
        std::cout << "episode " << e << ": return " << r.returns[e] << " (mean over agents)\n";
    }
  } catch (const infobot::ConfigError& e) {
    std::cerr << "infobot: error: " << e.what() << "\n";
    return 2;
  } catch (const infobot::RuntimeError& e) {
    std::cerr << "infobot: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "infobot: internal error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
