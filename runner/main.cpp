// runner/main.cpp — the `infobot` command line (CLI11).
//
//   infobot list [--names]           every registered scenario with its parameter table
//   infobot validate FILE            check an experiment file; print each variant's resolved config
//   infobot run FILE [...]           run the experiment: variants x seeds, in parallel, with report
//   infobot eval CHECKPOINT [...]    evaluate a trained checkpoint (on its scenario or another)
//   infobot render TARGET [...]      PNG frames and a GIF of episodes (scenario name or JSON file;
//                                    --checkpoint plays a trained policy)
//   infobot heatmap CHECKPOINT [...] decision-state maps of a trained grid agent (KL and visits per cell)
//   infobot replay CHECKPOINT [...]  a self-contained HTML viewer of episodes of a trained policy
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
#include <limits>
#include <filesystem>
#include <iostream>
#include <thread>

#include "core/error.h"
#include "runner/catalogue.h"
#include "runner/experiment.h"
#include "runner/launcher.h"
#include "runner/process.h"
#include "runner/render_run.h"
#include "runner/report_html.h"
#include "runner/report.h"
#include "runner/run_files.h"
#include "runner/train_run.h"
#include "scenarios/scenario.h"

#ifndef INFOBOT_SOURCE_DIR
#define INFOBOT_SOURCE_DIR "."
#endif

namespace {

std::atomic<bool> g_stop{false};
// SIGINT and SIGTERM under `infobot train`: the run stops after its current update, with a checkpoint.
void OnStop(int) { g_stop = true; }

// The path of this binary (for the launcher's job processes); argv[0] when /proc/self/exe is unreadable.
std::string SelfExe(const char* argv0) {
  char buf[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof(buf) - 1);
  if (n > 0) return std::string(buf, static_cast<size_t>(n));
  return argv0;
}

// The subcommands and the variables CLI11 writes their options into. CLI11 keeps their addresses,
// so an Args is built in place and never copied.
struct Args {
  CLI::App *list = nullptr, *validate = nullptr, *run = nullptr, *train = nullptr, *eval = nullptr, *render = nullptr,
           *heatmap = nullptr, *report = nullptr, *replay = nullptr;
  bool names_only = false, markdown = false;

  std::string validate_file;
  std::vector<std::string> validate_set;

  std::string run_file;
  infobot::runner::LaunchOptions lo;

  std::string train_dir;
  bool train_resume = false;

  std::string eval_ckpt, eval_scenario;
  std::vector<std::string> eval_params;
  int eval_episodes = 100;
  bool eval_stochastic = false, eval_greedy = false;

  std::string render_target, render_ckpt;
  std::vector<std::string> render_params;
  infobot::runner::RenderOptions ro;
  bool no_png = false, render_greedy = false;
  int64_t render_seed = 0;

  std::string heat_ckpt, heat_scenario;
  std::vector<std::string> heat_params;
  int heat_episodes = 200;
  bool heat_greedy = false;
  infobot::runner::HeatmapOptions ho;

  std::string report_dir;

  std::string replay_ckpt, replay_target;
  std::vector<std::string> replay_params;
  infobot::runner::ReplayOptions rp;
  int64_t replay_seed = 0;
  bool replay_greedy = false, replay_stochastic = false;
};

// `infobot list` and `infobot validate`.
void AddListAndValidate(CLI::App& app, Args& a) {
  a.list = app.add_subcommand("list", "print every registered scenario and algorithm with its parameter table");
  a.list->add_flag("--names", a.names_only, "print the scenario names only");
  a.list->add_flag("--markdown", a.markdown, "print docs/scenarios.md (the tables as Markdown)");

  a.validate = app.add_subcommand("validate", "check an experiment file and print its resolved config");
  a.validate->add_option("FILE", a.validate_file, "experiment JSON file")->required();
  a.validate->add_option("--set", a.validate_set, "override path=value (e.g. agent.options.lr=0.001), repeatable");
}

// `infobot run` and `infobot train`.
void AddRunAndTrain(CLI::App& app, Args& a) {
  auto* run = a.run =
      app.add_subcommand("run", "run an experiment: every variant x seed, in parallel, then the report");
  infobot::runner::LaunchOptions& lo = a.lo;
  run->add_option("FILE", a.run_file, "experiment JSON file")->required();
  run->add_option("--variant", lo.plan.variants, "run only this variant, or every point of a swept one (repeatable)");
  run->add_option("--seeds", lo.plan.seeds, "run seeds 0..N-1 instead of the file's seeds")
      ->check(CLI::Range(int64_t{1}, int64_t{1000}));
  run->add_option("--jobs,-j", lo.jobs, "runs at a time (default: the number of cores)")->check(CLI::Range(1, 256));
  run->add_flag("--resume", lo.resume, "skip complete runs, continue the others from their last checkpoint");
  run->add_flag("--force", lo.force, "delete this experiment's existing run folders and start over");
  run->add_option("--out", lo.out, "output folder (replaces the file's \"output\", default runs)");
  run->add_option("--set", lo.plan.set, "override path=value (e.g. budget.env_steps=50000), repeatable");

  a.train = app.add_subcommand("train", "run one prepared run folder (what `run` starts for each job)");
  a.train->add_option("RUN_DIR", a.train_dir, "runs/<experiment>/<variant>/seed-<k> holding config.json")->required();
  a.train->add_flag("--resume", a.train_resume, "continue from checkpoints/latest.pt when it exists");
}

// `infobot eval`.
void AddEval(CLI::App& app, Args& a) {
  auto* eval = a.eval = app.add_subcommand("eval", "evaluate a checkpoint on its scenario or another");
  eval->add_option("CHECKPOINT", a.eval_ckpt, "runs/.../checkpoints/latest.pt")->required();
  eval->add_option("--scenario", a.eval_scenario, "a scenario name or JSON file (default: the run's own scenario)");
  eval->add_option("--param,-p", a.eval_params, "scenario parameter override name=value (repeatable)");
  eval->add_option("--episodes", a.eval_episodes, "episodes")->check(CLI::Range(1, 1000000));
  eval->add_flag("--stochastic", a.eval_stochastic, "sample actions (default: as the run's evaluation.greedy)");
  eval->add_flag("--greedy", a.eval_greedy, "mode actions and the bottleneck's mean (default: as the run's)")
      ->excludes("--stochastic");
}

// `infobot render`.
void AddRender(CLI::App& app, Args& a) {
  auto* render = a.render =
      app.add_subcommand("render", "write PNG frames and an animated GIF of episodes (random or trained policy)");
  infobot::runner::RenderOptions& ro = a.ro;
  render->add_option("TARGET", a.render_target,
                     "a scenario name (infobot list) or an experiment/scenario JSON file; with --checkpoint, "
                     "optional (default: the run's scenario)");
  render->add_option("--checkpoint", a.render_ckpt,
                     "play this trained policy (runs/.../checkpoints/latest.pt) instead "
                     "of the random one");
  render->add_flag("--greedy", a.render_greedy, "with --checkpoint: mode actions and the bottleneck's mean");
  render->add_option("--param,-p", a.render_params, "scenario parameter override name=value (repeatable)");
  render->add_option("--out", ro.out_dir, "output folder (default renders/<scenario>)");
  render->add_option("--seed", a.render_seed, "seed (the episode instance 0 of a run with this seed starts with)")
      ->check(CLI::Range(int64_t{0}, std::numeric_limits<int64_t>::max()).description("an integer >= 0"));
  render->add_option("--episodes", ro.episodes, "episodes to play")->check(CLI::Range(1, 100));
  render->add_option("--max-frames", ro.max_frames, "stop after this many frames (0: no limit)")
      ->check(CLI::Range(0, 100000));
  render->add_option("--size", ro.size, "image side in pixels")->check(CLI::Range(64, 4096));
  render->add_option("--frame-ms", ro.frame_ms, "GIF delay per frame in milliseconds")->check(CLI::Range(10, 10000));
  render->add_flag("--no-png", a.no_png, "write the GIF only");
  render->add_flag("--force", ro.force, "overwrite an earlier render in the output folder");
}

// `infobot heatmap` and `infobot report`.
void AddHeatmapAndReport(CLI::App& app, Args& a) {
  auto* heatmap = a.heatmap =
      app.add_subcommand("heatmap", "per-cell mean KL and visits of a trained agent on a grid scenario");
  heatmap->add_option("CHECKPOINT", a.heat_ckpt, "runs/.../checkpoints/latest.pt")->required();
  heatmap->add_option("--scenario", a.heat_scenario, "a scenario name or JSON file (default: the run's own scenario)");
  heatmap->add_option("--param,-p", a.heat_params, "scenario parameter override name=value (repeatable)");
  heatmap->add_option("--episodes", a.heat_episodes, "episodes")->check(CLI::Range(1, 1000000));
  heatmap->add_flag("--greedy", a.heat_greedy,
                    "mode actions and the bottleneck's mean (default: sample, as in training)");
  heatmap->add_option("--out", a.ho.out_dir, "output folder (default <run>/heatmap)");
  heatmap->add_option("--size", a.ho.size, "image side in pixels")->check(CLI::Range(64, 4096));
  heatmap->add_flag("--force", a.ho.force, "overwrite an earlier heatmap in the output folder");

  a.report = app.add_subcommand("report", "write the comparison table (report.md, report.csv) and plots");
  a.report->add_option("EXPERIMENT_DIR", a.report_dir, "runs/<experiment>")->required();
}

// `infobot replay`.
void AddReplay(CLI::App& app, Args& a) {
  auto* replay = a.replay = app.add_subcommand(
      "replay", "write a self-contained HTML viewer of a trained policy's episodes (scene, actions, KL, messages)");
  replay->add_option("CHECKPOINT", a.replay_ckpt, "runs/.../checkpoints/latest.pt")->required();
  replay->add_option("TARGET", a.replay_target, "a scenario name or JSON file (default: the run's own scenario)");
  replay->add_option("--param,-p", a.replay_params, "scenario parameter override name=value (repeatable)");
  replay->add_option("--episodes", a.rp.episodes, "episodes to play")->check(CLI::Range(1, 100));
  replay->add_flag("--greedy", a.replay_greedy, "mode actions and the bottleneck's mean (default: as the run's)");
  replay->add_flag("--stochastic", a.replay_stochastic, "sample actions (default: as the run's evaluation.greedy)")
      ->excludes("--greedy");
  replay->add_option("--seed", a.replay_seed, "seed (the episode instance 0 of a run with this seed starts with)")
      ->check(CLI::Range(int64_t{0}, std::numeric_limits<int64_t>::max()));
  replay->add_option("--out", a.rp.out_file, "the HTML file (default <run>/replay.html)");
  replay->add_option("--size", a.rp.size, "scene side in pixels")->check(CLI::Range(64, 2048));
  replay->add_flag("--force", a.rp.force, "overwrite an existing file");
}

// `infobot replay CHECKPOINT`: writes the viewer and says what it holds.
void Replay(Args& a) {
  std::optional<bool> greedy;
  if (a.replay_greedy || a.replay_stochastic) greedy = a.replay_greedy;
  a.rp.seed = static_cast<uint64_t>(a.replay_seed);
  const auto r = infobot::runner::ReplayCheckpoint(a.replay_ckpt, a.replay_target, a.replay_params, greedy, a.rp);
  std::cout << "wrote " << r.file << " (" << r.lengths.size() << " episode(s), " << (r.bytes + 1023) / 1024
            << " KiB; open it in a browser)\n";
  for (size_t e = 0; e < r.returns.size(); ++e)
    std::cout << "episode " << e << ": " << r.lengths[e] << " steps, return " << r.returns[e] << " (mean over agents)\n";
}

// `infobot validate FILE`: the resolved plan on stdout, itself a valid experiment file
// (PlanToJson), then "FILE: ok" on stderr.
void Validate(const std::string& file, const std::vector<std::string>& set) {
  infobot::runner::PlanOptions po;
  po.set = set;
  const auto plan = infobot::runner::LoadPlanFile(file, po);
  std::cout << infobot::runner::PlanToJson(plan).dump(2) << "\n";
  std::cerr << file << ": ok (" << plan.variants.size() << " variant(s))\n";
}

// `infobot train RUN_DIR`: SIGINT and SIGTERM stop it at its next checkpoint; a failure is also
// written to the run's summary.json. Returns the exit status.
int Train(const std::string& dir, bool resume) {
  struct sigaction sa = {};
  sa.sa_handler = OnStop;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  try {
    return infobot::runner::TrainRun(dir, resume, &g_stop, std::cout);
  } catch (const std::exception& e) {
    // Leave the reason in the run's summary too (the launcher shows the log's last line), unless
    // another process is training this run right now (its summary is not ours to change).
    std::cerr << "infobot: error: " << e.what() << "\n";
    if (!infobot::runner::RunLock::Held(dir)) infobot::runner::MarkRunFailed(dir, e.what());
    return dynamic_cast<const infobot::ConfigError*>(&e) ? 2 : 1;
  }
}

// `infobot report EXPERIMENT_DIR`: writes and prints the report, then runs the plot script.
void Report(const std::string& dir, const std::string& plot_script) {
  const auto r = infobot::runner::WriteReport(dir);
  std::cout << r.markdown << "\nwrote " << r.markdown_path << " and " << r.csv_path << "\n";
  std::cout.flush();
  if (infobot::runner::RunProgram({"/usr/bin/python3", plot_script, dir}, /*quiet=*/false) != 0)
    std::cerr << "infobot: plots skipped (scripts/plot needs Debian's python3-matplotlib: scripts/setup installs it)\n";
  std::cout << "wrote " << infobot::runner::WriteReportHtml(dir, r.markdown) << " (the tables and plots in one page)\n";
}

// `infobot render` with the random policy: TARGET is required, the output folder defaults to
// renders/<scenario> ('/' in the name becoming '_').
infobot::runner::RenderResult RenderRandom(Args& a) {
  if (a.render_target.empty())
    throw infobot::ConfigError("TARGET", "name a scenario or a JSON file (or pass --checkpoint)");
  if (a.render_greedy) throw infobot::ConfigError("--greedy", "only with --checkpoint (the random policy has no mode)");
  const auto scenario = infobot::runner::ScenarioFromTarget(a.render_target, a.render_params);
  if (a.ro.out_dir.empty()) {
    std::string name = scenario->info().name;
    for (char& c : name)
      if (c == '/') c = '_';
    a.ro.out_dir = "renders/" + name;
  }
  return infobot::runner::RenderEpisodes(scenario, a.ro);
}

// `infobot render`: plays the episodes (a checkpoint's policy or the random one) and prints what
// it wrote and each episode's return.
void Render(Args& a) {
  a.ro.seed = static_cast<uint64_t>(a.render_seed);
  a.ro.pngs = !a.no_png;
  infobot::runner::RenderResult r;
  if (!a.render_ckpt.empty())
    r = infobot::runner::RenderCheckpoint(a.render_ckpt, a.render_target, a.render_params, a.render_greedy, a.ro);
  else
    r = RenderRandom(a);
  std::cout << "wrote " << r.gif << " (" << r.frames << " frames, " << r.actor << ")";
  if (!r.pngs.empty())
    std::cout << " and " << r.pngs.size() << " PNG frames in " << std::filesystem::path(r.gif).parent_path().string();
  std::cout << "\n";
  for (size_t e = 0; e < r.returns.size(); ++e)
    std::cout << "episode " << e << ": return " << r.returns[e] << " (mean over agents)\n";
}

// Runs the parsed subcommand; returns the exit status (errors are thrown).
int RunCommand(Args& a, const char* argv0) {
  const std::string plot_script = std::string(INFOBOT_SOURCE_DIR) + "/scripts/plot";
  if (*a.list) {
    std::cout << (a.markdown ? infobot::runner::CatalogueMarkdown() : infobot::runner::CatalogueText(a.names_only));
  } else if (*a.validate) {
    Validate(a.validate_file, a.validate_set);
  } else if (*a.run) {
    a.lo.self_exe = SelfExe(argv0);
    a.lo.plot_script = plot_script;
    return infobot::runner::LaunchExperiment(a.run_file, a.lo, std::cout);
  } else if (*a.train) {
    return Train(a.train_dir, a.train_resume);
  } else if (*a.eval) {
    std::optional<bool> greedy;
    if (a.eval_greedy || a.eval_stochastic) greedy = a.eval_greedy;
    infobot::runner::EvalCheckpoint(a.eval_ckpt, a.eval_scenario, a.eval_params, a.eval_episodes, greedy, std::cout);
  } else if (*a.heatmap) {
    infobot::runner::HeatmapCheckpoint(a.heat_ckpt, a.heat_scenario, a.heat_params, a.heat_episodes, a.heat_greedy,
                                       a.ho, std::cout);
  } else if (*a.report) {
    Report(a.report_dir, plot_script);
  } else if (*a.render) {
    Render(a);
  } else if (*a.replay) {
    Replay(a);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // A file size limit (ulimit -f) fails the write (EFBIG) that crosses it, reported as a full disk
  // is, instead of killing the process mid-write (and leaving a temporary file behind).
  signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"infobot: information-bottleneck RL scenarios and experiments"};
  app.require_subcommand(1);
  Args a;
  AddListAndValidate(app, a);
  AddRunAndTrain(app, a);
  AddEval(app, a);
  AddRender(app, a);
  AddHeatmapAndReport(app, a);
  AddReplay(app, a);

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

  try {
    return RunCommand(a, argv[0]);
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
}
