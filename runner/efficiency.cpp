// runner/efficiency.cpp — see efficiency.h.
#include "runner/efficiency.h"

#include <cmath>
#include <cstdio>
#include <limits>

namespace infobot::runner {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string Num(double v) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

// Env steps as whole numbers ("600000", not "6e+05").
std::string Steps(double v) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof(b), "%.0f", v);
  return b;
}

}  // namespace

double StepsToReach(const Curve& c, double target, bool rising) {
  for (size_t i = 0; i < c.values.size(); ++i)
    if (rising ? c.values[i] >= target : c.values[i] <= target) return c.steps[i];
  return kNaN;
}

EfficiencyTable MeasureEfficiency(const std::string& metric, const std::string& reference, double fraction,
                                  const std::map<std::string, std::vector<Curve>>& curves,
                                  const std::vector<std::string>& variants) {
  EfficiencyTable t;
  t.metric = metric;
  t.reference = reference;
  t.fraction = fraction;
  const auto ref = curves.find(reference);
  int n = 0;
  if (ref != curves.end())
    for (const Curve& c : ref->second)
      if (!c.values.empty()) t.start += c.values.front(), t.level += c.values.back(), ++n;
  if (n == 0) {
    t.problem = "the reference variant \"" + reference + "\" has no complete run that logged " + metric;
    return t;
  }
  t.start /= n;
  t.level /= n;
  t.target = t.start + fraction * (t.level - t.start);
  const bool rising = t.level >= t.start;
  for (const std::string& v : variants) {
    EfficiencyRow row;
    row.variant = v;
    std::vector<double> steps;
    const auto it = curves.find(v);
    if (it != curves.end())
      for (const Curve& c : it->second) {
        ++row.runs;
        const double s = StepsToReach(c, t.target, rising);
        if (!std::isnan(s)) steps.push_back(s);
      }
    row.reached = static_cast<int>(steps.size());
    row.mean = row.std = kNaN;
    if (!steps.empty()) {
      row.mean = 0;
      for (double s : steps) row.mean += s;
      row.mean /= static_cast<double>(steps.size());
      if (steps.size() > 1) {
        double ss = 0;
        for (double s : steps) ss += (s - row.mean) * (s - row.mean);
        row.std = std::sqrt(ss / static_cast<double>(steps.size() - 1));
      }
    }
    t.rows.push_back(row);
  }
  return t;
}

std::string EfficiencyMarkdown(const EfficiencyTable& t) {
  std::string md = "## Sample efficiency\n\n";
  if (!t.problem.empty()) return md + "No table: " + t.problem + ".\n";
  md += "Env steps until `" + t.metric + "` first reaches " + Num(t.target) + ", " + Num(100 * t.fraction) +
        " % of the way from " + t.reference + "'s start (" + Num(t.start) + ", the mean first logged value) to its level (" +
        Num(t.level) + ", the mean last one); mean ± std over the runs that reached it.\n\n";
  md += "| variant | reached | env steps |\n|---|---|---|\n";
  for (const EfficiencyRow& r : t.rows) {
    std::string steps = r.reached == 0 ? "–" : Steps(r.mean);
    if (r.reached > 1) steps += " ± " + Steps(r.std);
    md += "| " + r.variant + " | " + std::to_string(r.reached) + " / " + std::to_string(r.runs) + " | " + steps + " |\n";
  }
  return md;
}

std::string EfficiencyCsv(const EfficiencyTable& t) {
  std::string csv = "variant,runs,reached,steps_mean,steps_std\n";
  for (const EfficiencyRow& r : t.rows)
    csv += r.variant + "," + std::to_string(r.runs) + "," + std::to_string(r.reached) + "," + Steps(r.mean) + "," + Steps(r.std) + "\n";
  return csv;
}

}  // namespace infobot::runner
