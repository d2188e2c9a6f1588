// runner/train_run.h — one run: train the run's agent (run_agent.h) for the budget of
// runs/<experiment>/<variant>/seed-<k>/config.json, writing that folder's files (run_files.h).
// This is what `infobot train RUN_DIR` executes in the process the launcher starts per run.
//
// The loop: Update(); every `log.every` env steps a metrics row (and a progress
// line "P <env_steps> <budget> <sps> <return>" on `progress`); every `evaluation.every` env steps
// and at the end an evaluation on each evaluation scenario (agents/evaluate.h); every
// `checkpoint.every` env steps and at the end a checkpoint. Schedules are crossings of multiples of
// those step counts, so a resumed run logs, evaluates and checkpoints at the same points.
//
// Interruption: when *stop becomes true (SIGINT/SIGTERM), the current update finishes, a checkpoint
// is written, summary.json says "interrupted", and the run returns 130. With `resume` the run loads
// checkpoints/latest.pt (network, optimiser, generators, counters, environments), cuts the metrics
// files back to that point and continues: with one thread the rows it writes equal an uninterrupted
// run's, except the wall-time columns. Every agent checkpoints, the random one included.
#pragma once

#include <atomic>
#include <ostream>
#include <optional>
#include <string>
#include <vector>

#include "runner/heatmap.h"
#include "runner/render_run.h"
#include "runner/replay.h"

namespace infobot::runner {

// Returns the process exit status: 0 complete, 130 interrupted. Errors are thrown (ConfigError for
// a bad config.json, RuntimeError for faults); summary.json then says "failed".
int TrainRun(const std::string& run_dir, bool resume, const std::atomic<bool>* stop, std::ostream& progress);

// `infobot eval CHECKPOINT`: loads the run around a checkpoint and evaluates it on its own scenario
// or on `scenario_target` (a name or JSON file, with `params` overrides) for `episodes` episodes,
// greedy or sampling as `greedy` says, else as the run's own evaluation.greedy (printed either way).
void EvalCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                    const std::vector<std::string>& params, int episodes, std::optional<bool> greedy,
                    std::ostream& out);

// `infobot render --checkpoint CHECKPOINT`: the trained policy plays the episodes of RenderEpisodes
// (render_run.h) on its run's scenario (with `params`) or `scenario_target`; sampling as in
// training unless `greedy`. options.out_dir defaults to <run>/render.
RenderResult RenderCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                              const std::vector<std::string>& params, bool greedy, RenderOptions options);

// `infobot replay CHECKPOINT`: the trained policy plays options.episodes episodes on its run's
// scenario (with `params`) or `scenario_target`, greedy or sampling as `greedy` says, else as the
// run's evaluation.greedy, through the run's gate; writes replay.h's HTML viewer with the run's
// config and the checkpoint's step in its header. options.out_file defaults to <run>/replay.html.
ReplayResult ReplayCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                              const std::vector<std::string>& params, std::optional<bool> greedy,
                              ReplayOptions options);

// `infobot heatmap CHECKPOINT`: plays `episodes` evaluation episodes like EvalCheckpoint and writes
// the decision-state maps of heatmap.h (per-cell mean KL and visits, the KL per kind of cell) into
// options.out_dir (default <run>/heatmap). ConfigError when the scenario is not a cell world.
void HeatmapCheckpoint(const std::string& checkpoint, const std::string& scenario_target,
                       const std::vector<std::string>& params, int episodes, bool greedy, HeatmapOptions options,
                       std::ostream& out);

}  // namespace infobot::runner
