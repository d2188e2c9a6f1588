// runner/report.h — `infobot report EXPERIMENT_DIR`: the comparison table of an
// experiment's runs (runs/<experiment>/), from each run's summary.json.
//
// For every variant and metric of the runs' final values: n (complete runs), mean, sample standard
// deviation, and the 95 % confidence interval of the mean, mean +- t(0.975, n - 1) * std / sqrt(n)
// (Student's t; with one run the interval is undefined and left empty). Written as
//   EXPERIMENT_DIR/report.csv  variant, metric, n, mean, std, ci95_low, ci95_high, reference, source
//   EXPERIMENT_DIR/report.md   one column per variant, one row per headline metric (evaluation
//                              results first; losses and lengths only in the CSV), each cell
//                              "mean ± std [95 % CI]", the paper's figure beside ours where the
//                              experiment declares a reference.
// Runs that are not complete are listed and left out of the statistics.
#pragma once

#include <string>
#include <vector>

namespace infobot::runner {

struct MetricStats {
  std::string variant, metric;
  int n = 0;
  double mean = 0, std = 0, ci_low = 0, ci_high = 0;  // ci_* NaN when n < 2
  bool has_reference = false;
  double reference = 0;
  std::string source;
};

struct ReportResult {
  std::vector<MetricStats> stats;
  std::vector<std::string> incomplete;  // run folders left out
  std::string markdown;                 // the text of report.md
  std::string markdown_path, csv_path;
};

// The two-sided 95 % Student-t quantile for `dof` degrees of freedom (dof >= 1).
double StudentT95(int dof);

// Throws RuntimeError when the folder holds no runs.
ReportResult WriteReport(const std::string& experiment_dir);

}  // namespace infobot::runner
