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
//
// No LibTorch here: the report and the launcher read these too.
#pragma once

#include <string>
#include <vector>

#include "core/json_reader.h"

namespace infobot::runner {

// Writes `text` to `path` through a temporary file and a rename (RuntimeError naming the path).
void WriteFileAtomic(const std::string& path, const std::string& text);
// Reads a whole file (RuntimeError naming the path).
std::string ReadFile(const std::string& path);

// Metrics files: a CSV with a fixed header and a JSON-lines twin.
class MetricsWriter {
 public:
  // Opens (creating or appending to) dir/metrics.csv and dir/metrics.jsonl. With `keep_until_update`
  // >= 0 the existing files are first cut to the rows whose "update" is <= that value (a resumed
  // run rewrites what came after its checkpoint); with -1 they are started afresh.
  MetricsWriter(const std::string& dir, std::vector<std::string> columns, int64_t keep_until_update);
  // `row` holds a value (number) or null for each column name; missing names are empty.
  void Write(const Json& row);

 private:
  std::string csv_, jsonl_;
  std::vector<std::string> columns_;
};

// Reads metrics.csv into column -> values (NaN for empty cells).
struct MetricsTable {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
};
MetricsTable ReadMetricsCsv(const std::string& path);

}  // namespace infobot::runner
