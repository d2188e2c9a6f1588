// scenarios/runner/main.cpp — the `infobot` command line (CLI11).
//
//   infobot list                 every registered scenario with its parameter table
//   infobot validate FILE        check an experiment file; prints the resolved config
//   infobot run FILE [--seeds N] run the experiment
//
// Exit status: 0 success, 2 a config or usage error (one line on stderr naming the JSON path),
// 1 a runtime fault.
#include <CLI/CLI.hpp>
#include <iostream>

#include "scenarios/error.h"
#include "scenarios/runner/experiment.h"
#include "scenarios/runner/random_run.h"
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
