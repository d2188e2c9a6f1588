// runner/launcher.h — `infobot run FILE`: expands the experiment into runs (variants x
// seeds), prepares runs/<experiment>/<variant>/seed-<k>/ (config.json), and runs them `jobs` at a
// time, each in its own process (`infobot train RUN_DIR`, one LibTorch/OpenBLAS thread), showing
// one live progress line per job on a terminal (plain periodic lines otherwise), then a summary
// table and the report (report.h) with its plots (scripts/plot).
//
// Folders: an existing run folder is never overwritten: without --resume or --force the command
// stops before running anything. --resume skips complete runs and continues the others from their
// last checkpoint (refusing when the experiment file changed since: config.json must match);
// --force deletes this plan's run folders first.
// Interruption: Ctrl-C (SIGINT) or SIGTERM reaches every job, which finishes its current update,
// writes a checkpoint and exits; no new job starts; the exit status is 130. A job whose launcher
// dies is killed with it (PR_SET_PDEATHSIG) and resumes from its last checkpoint.
#pragma once

#include <ostream>
#include <string>

#include "runner/experiment.h"

namespace infobot::runner {

struct LaunchOptions {
  PlanOptions plan;
  int jobs = 0;          // 0: the number of cores
  bool resume = false;
  bool force = false;
  std::string out;       // replaces the file's "output"
  std::string self_exe;  // the infobot binary (for the job processes)
  std::string plot_script;  // scripts/plot; empty or missing: no plots
};

// Returns the exit status: 0 all complete, 1 a run failed, 130 interrupted. Config and folder
// problems are ConfigErrors thrown before anything runs.
int LaunchExperiment(const std::string& file, const LaunchOptions& options, std::ostream& out);

}  // namespace infobot::runner
