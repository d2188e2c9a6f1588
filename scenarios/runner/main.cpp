// scenarios/runner/main.cpp — the `infobot` command line (CLI11).
//
//   infobot list                 every registered scenario with its parameter table
//   infobot validate FILE        check an experiment file; prints the resolved config
//   infobot run FILE [--seeds N] run the experiment
//   infobot render TARGET [...]  PNG frames and a GIF of an episode (scenario name or JSON file)
//
// Exit status: 0 success, 2 a config or usage error (one line on stderr naming the JSON path),
// 1 a runtime fault.
#include <CLI/CLI.hpp>
#include <iostream>

#include "scenarios/error.h"
#include "scenarios/runner/experiment.h"
#include "scenarios/runner/random_run.h"
#include "scenarios/runner/render_run.h"
#include "scenarios/scenario.h"

namespace {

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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"infobot: information-bottleneck RL scenarios and experiments"};
  app.require_subcommand(1);

  auto* list = app.add_subcommand("list", "print every registered scenario with its parameter table");
  bool names_only = false;
  list->add_flag("--names", names_only, "print the names only");

  auto* validate = app.add_subcommand("validate", "check an experiment file and print its resolved config");
  std::string validate_file;
  validate->add_option("FILE", validate_file, "experiment JSON file")->required();

  auto* run = app.add_subcommand("run", "run an experiment file");
  std::string run_file;
  int64_t seeds_override = 0;
  run->add_option("FILE", run_file, "experiment JSON file")->required();
  run->add_option("--seeds", seeds_override, "run seeds 0..N-1 instead of the file's seeds")
      ->check(CLI::Range(int64_t{1}, int64_t{1000}));

  auto* render = app.add_subcommand("render", "write PNG frames and an animated GIF of episodes (random policy)");
  std::string render_target;
  std::vector<std::string> render_params;
  infobot::runner::RenderOptions ro;
  bool no_png = false;
  int64_t render_seed = 0;
  render->add_option("TARGET", render_target, "a scenario name (infobot list) or an experiment/scenario JSON file")
      ->required();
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
    if (*list) {
      ListScenarios(names_only);
    } else if (*validate) {
      const auto e = infobot::runner::LoadExperimentFile(validate_file);
      std::cout << e.resolved.dump(2) << "\n";
      std::cerr << validate_file << ": ok\n";
    } else if (*run) {
      auto e = infobot::runner::LoadExperimentFile(run_file);
      if (seeds_override > 0) {
        e.seeds.clear();
        for (int64_t s = 0; s < seeds_override; ++s) e.seeds.push_back(static_cast<uint64_t>(s));
      }
      std::vector<infobot::runner::EpisodeStats> stats;
      for (uint64_t seed : e.seeds) stats.push_back(infobot::runner::RunRandom(e, seed));
      infobot::runner::PrintStats(e, stats, std::cout);
    } else if (*render) {
      const auto scenario = infobot::runner::ScenarioFromTarget(render_target, render_params);
      if (ro.out_dir.empty()) {
        std::string name = scenario->info().name;
        for (char& c : name)
          if (c == '/') c = '_';
        ro.out_dir = "renders/" + name;
      }
      ro.seed = static_cast<uint64_t>(render_seed);
      ro.pngs = !no_png;
      const auto r = infobot::runner::RenderEpisodes(scenario, ro);
      std::cout << "wrote " << r.gif << " (" << r.frames << " frames)";
      if (!r.pngs.empty()) std::cout << " and " << r.pngs.size() << " PNG frames in " << ro.out_dir;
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
