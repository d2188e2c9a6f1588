// runner/efficiency.h — the report's sample-efficiency table (the experiment's "efficiency"):
// how many env steps each run takes to come within a fraction of a reference variant's level.
//
// For a metric logged in metrics.csv (a training-window column such as "success", or an
// evaluation column "eval/train/..."), the reference variant's runs give a start (the mean of
// their first logged values) and a level (the mean of their last logged values); the target is
//   start + fraction * (level - start),
// that fraction of the way from where the reference starts to where it ends, whichever way the
// metric moves (a reward that rises from -0.9 to -0.4 has its 90 % target at -0.45). A run's
// steps are the `step` of its first row at or beyond the target; a run that never gets there
// counts as not reached. Per variant: runs, runs that reached, and the mean ± sample std of the
// steps over those that did. Written as a section of report.md and as
//   EXPERIMENT_DIR/report_efficiency.csv  variant, runs, reached, steps_mean, steps_std
#pragma once

#include <map>
#include <string>
#include <vector>

namespace infobot::runner {

// One run's logged values of the metric, rows without a value left out.
struct Curve {
  std::string seed;           // its run folder, "seed-<k>"
  std::vector<double> steps;  // env steps, increasing
  std::vector<double> values;
};

struct EfficiencyRow {
  std::string variant;
  int runs = 0, reached = 0;
  double mean = 0, std = 0;  // NaN when no run reached (std NaN below 2)
};

struct EfficiencyTable {
  std::string metric, reference;
  double fraction = 0.9, start = 0, level = 0, target = 0;
  std::vector<EfficiencyRow> rows;  // in `variants` order
  std::string problem;              // why there is no table ("" when there is one)
};

// The first step of `c` whose value is at or beyond `target` (>= when `rising`, else <=); NaN
// when none is.
double StepsToReach(const Curve& c, double target, bool rising);

EfficiencyTable MeasureEfficiency(const std::string& metric, const std::string& reference, double fraction,
                                  const std::map<std::string, std::vector<Curve>>& curves,
                                  const std::vector<std::string>& variants);

std::string EfficiencyMarkdown(const EfficiencyTable& t);
std::string EfficiencyCsv(const EfficiencyTable& t);

}  // namespace infobot::runner
