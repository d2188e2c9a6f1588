// runner/run_files.h — the files of one run folder, runs/<experiment>/<variant>/seed-<k>/:
//
//   config.json        the run's fully resolved config (a valid experiment file: one variant, one seed)
//   metrics.csv        one row per log point: step, update, wall_seconds, sps, episodes, return,
//   metrics.jsonl      length, the scenario's episode metrics (window means), the losses, and
//                      eval/<label>/<metric> columns (empty where no evaluation happened)
//   checkpoints/       latest.pt (trainer state) and latest.json ({"env_steps", "updates",
//                      "wall_seconds"}), both replaced atomically
//   summary.json       {"status": "running" | "complete" | "interrupted" | "failed", "env_steps",
//                      "updates", "wall_seconds", "final": {metric: value}} (atomic)
//   log.txt            the run's own messages (stderr of its process)
//   tb/                TensorBoard events files (events.out.tfevents.<unix-seconds>.<hostname>): each
//                      metrics row's finite columns as scalars at its step; a resumed run starts a
//                      new file that opens with a SessionLog START just after the last kept row
//                      (`tensorboard --logdir runs/` shows the curves)
//
// No LibTorch here: the report and the launcher read these too.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/files.h"
#include "core/json_reader.h"
#include "runner/tensorboard.h"

namespace infobot::runner {

using infobot::WriteFileAtomic;  // core/files.h: PATH.tmp, then a rename; PATH kept on failure
// Reads a whole file (RuntimeError naming the path).
std::string ReadFile(const std::string& path);

// A run folder's lock (RUN/.lock, an flock): `infobot train` holds it while it runs and the kernel
// releases it however the process ends, so a summary that says "running" with the lock free was
// left by a job that was killed. Acquiring a lock another process holds is a RuntimeError.
class RunLock {
 public:
  explicit RunLock(const std::string& run_dir);
  ~RunLock();
  RunLock(const RunLock&) = delete;
  RunLock& operator=(const RunLock&) = delete;
  // Whether a live process holds the run's lock now.
  static bool Held(const std::string& run_dir);

 private:
  int fd_ = -1;
};

// Reads a summary.json and checks its shape: an object whose "status" is a string, "env_steps"
// and "updates" counts, "wall_seconds" a number and "final" an object of numbers or nulls, where
// present. Anything else is a RuntimeError naming the file and the field.
Json ReadSummary(const std::string& path);
// Sets RUN/summary.json's status to "failed" with "error": why, keeping its other fields (a job
// that failed or was killed); a failure to write it is reported on stderr, not thrown.
void MarkRunFailed(const std::string& run_dir, const std::string& why);
// Data rows of RUN/metrics.csv (0 without the file).
int64_t MetricsRows(const std::string& run_dir);
// The "wall_seconds" of the last row of RUN/metrics.jsonl whose "update" is <= `update` (0 if none).
double WallSecondsAt(const std::string& run_dir, int64_t update);

// The run's status from its summary.json ("" without one): the summary's "status", except that
// "running" with nobody holding the run's lock reads "interrupted (killed?)".
std::string RunStatus(const std::string& run_dir);

// Metrics files: a CSV with a fixed header, a JSON-lines twin and TensorBoard scalars (dir/tb/).
class MetricsWriter {
 public:
  // Opens (creating or appending to) dir/metrics.csv and dir/metrics.jsonl, and starts a new events
  // file in dir/tb/. With `keep_until_update` >= 0 the existing files are first cut to the rows
  // whose "update" is <= that value (a resumed run rewrites what came after its checkpoint) and the
  // new events file opens with a SessionLog START at the step after the last kept row, which makes
  // TensorBoard drop the older files' events from that step on; with -1 the CSV and JSON-lines
  // files are started afresh and the old events files removed.
  MetricsWriter(const std::string& dir, std::vector<std::string> columns, int64_t keep_until_update);
  // `row` holds a value (number) or null for each column name; missing names are empty. The events
  // file gets one scalar per finite column but "step", at the row's "step", stamped with the clock.
  void Write(const Json& row);
  // The events file this writer appends to.
  const std::string& events_path() const { return tb_->path(); }

 private:
  std::string csv_, jsonl_;
  std::vector<std::string> columns_;
  std::unique_ptr<tensorboard::EventsWriter> tb_;
};

// Reads metrics.csv into column -> values (NaN for empty cells).
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};
MetricsTable ReadMetricsCsv(const std::string& path);

}  // namespace infobot::runner
