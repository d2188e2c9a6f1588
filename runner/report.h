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
//
// Where the runs' config.json declares "compare" (pairs of variants), every pair is tested on every
// headline metric (runner/compare.h): both sides' mean ± std (n), the difference of means, Welch's t,
// the Welch–Satterthwaite degrees of freedom, the two-sided p-value, and whether the two 95 %
// intervals above are apart; and, pairing the runs of the same seed (which share their evaluation
// episodes: an evaluation's environments are seeded from the run's seed alone), the mean paired
// difference over the seeds both sides have, with its 95 % interval (mean +- t(0.975, n - 1) *
// std / sqrt(n) of the differences) and whether that interval excludes 0. A pair side naming a
// swept variant stands for its point with the highest mean of that metric. Written as a section
// of report.md and as
//   EXPERIMENT_DIR/report_compare.csv  a, b, metric, a_variant, b_variant, a_n, a_mean, a_std, b_n,
//                                      b_mean, b_std, diff, t, dof, p, ci_separate, pairs,
//                                      paired_diff, paired_low, paired_high, paired_nonzero
// Where the configs declare "efficiency", the sample-efficiency table of runner/efficiency.h follows
// (report_efficiency.csv).
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace infobot::runner {

struct MetricStats {
  std::string variant, metric;
  int n = 0;
  double mean = 0, std = 0, ci_low = 0, ci_high = 0;  // ci_* NaN when n < 2
  bool has_reference = false;
  double reference = 0;
  std::string source;
  std::vector<std::pair<std::string, double>> by_seed;  // (seed folder, final value) of each run, in name order
};

// One pair of "compare" on one metric.
struct Comparison {
  std::string a, b;                  // as "compare" names them
  std::string a_variant, b_variant;  // the variants compared ("" when no run has the metric)
  std::string metric;
  int a_n = 0, b_n = 0;
  double a_mean = 0, a_std = 0, b_mean = 0, b_std = 0;
  double diff = 0, t = 0, dof = 0, p = 0;  // NaN when a side has n < 2; dof NaN when both stds are 0
  std::string separate;                    // the 95 % intervals apart: "yes", "no", or "n < 2"
  // Paired by seed: the seeds both sides ran, the mean of a - b over them and its 95 % interval
  // (NaN with fewer than 2 pairs), and whether the interval excludes 0 ("yes", "no", "n < 2").
  int pairs = 0;
  double paired_diff = 0, paired_low = 0, paired_high = 0;
  std::string paired_nonzero;
};

struct ReportResult {
  std::vector<MetricStats> stats;
  std::vector<Comparison> comparisons;
  std::vector<std::string> incomplete;  // run folders left out
  std::string markdown;                 // the text of report.md
  std::string efficiency_markdown;      // its "Sample efficiency" section ("" without "efficiency")
  std::string markdown_path, csv_path;
  std::string compare_csv_path;         // "" when the experiment compares nothing
};

// The two-sided 95 % Student-t quantile for `dof` degrees of freedom (dof >= 1).
double StudentT95(int dof);

// Throws RuntimeError when the folder holds no runs.
ReportResult WriteReport(const std::string& experiment_dir);

}  // namespace infobot::runner
