// runner/report.cpp — see report.h.
#include "runner/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

#include "core/error.h"
#include "core/json_reader.h"
#include "runner/compare.h"
#include "runner/efficiency.h"
#include "runner/run_files.h"

namespace infobot::runner {

namespace fs = std::filesystem;

double StudentT95(int dof) {
  static const double kT[30] = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
                                2.201,  2.179, 2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086,
                                2.080,  2.074, 2.069, 2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};
  INFOBOT_CHECK(dof >= 1);
  if (dof <= 30) return kT[dof - 1];
  if (dof <= 60) return 2.000;
  if (dof <= 120) return 1.980;
  return 1.960;
}

namespace {

std::string Num(double v) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

// Headline metrics for the Markdown table: evaluation results first, then the training window's
// return and scenario metrics; losses and bookkeeping stay in the long table.
bool Headline(const std::string& m) {
  static const char* kSkip[] = {"step", "update", "episodes", "policy_loss", "value_loss", "entropy", "bonus", "length"};
  for (const char* s : kSkip)
    if (m == s) return false;
  if (m.size() > 7 && m.compare(m.size() - 7, 7, "/length") == 0) return false;
  return true;
}

// A published figure an experiment's config declares for one of its metrics.
struct Reference {
  std::string metric;
  double value = 0;
  std::string source;
};

// What the report reads from an experiment folder's runs.
struct RunTable {
  std::map<std::string, std::map<std::string, std::vector<double>>> values;  // variant -> metric -> final values
  std::map<std::string, std::map<std::string, std::vector<std::string>>> seeds;  // the seed folder of each value
  std::map<std::string, std::vector<Reference>> refs;  // variant -> its first complete run's references
  std::vector<std::pair<std::string, std::string>> compare;  // every variant's "compare" pairs, each once
  std::map<std::string, std::string> base_of;          // a sweep point -> the variant it was swept from
  std::vector<std::string> variants, metric_order;     // as first seen
  std::map<std::string, int> complete;                 // complete runs per variant
  std::map<std::string, std::vector<fs::path>> run_dirs;  // the complete runs' folders per variant
  Json efficiency;                                     // the first config's "efficiency" (null: none)
  std::vector<std::string> headline;                   // the first config's "headline" metrics
  int runs = 0;                                        // runs with a summary.json
};

// The sorted subfolders of `dir` whose names start with `prefix`.
std::vector<fs::path> SortedSubfolders(const fs::path& dir, const std::string& prefix) {
  std::vector<fs::path> dirs;
  for (const auto& d : fs::directory_iterator(dir))
    if (d.is_directory() && d.path().filename().string().rfind(prefix, 0) == 0) dirs.push_back(d.path());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

// Reads what the report takes from a run's config.json: the references, the "compare" pairs and,
// for a sweep point, the variant it was swept from. A config that does not hold them as the loader
// writes them is refused by name.
void ReadConfig(const fs::path& file, const std::string& variant, RunTable& t) {
  const Json c = ParseJson(ReadFile(file.string()), file.string());
  auto& list = t.refs[variant];
  if (c.contains("reference"))
    for (const auto& r : c["reference"])
      list.push_back({r["metric"].get<std::string>(), r["value"].get<double>(), r["source"].get<std::string>()});
  if (c.contains("compare")) {
    for (const auto& p : c["compare"]) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_string() || !p[1].is_string())
        throw RuntimeError(file.string() + ": \"compare\" holds " + DescribeValue(p) + ", not a pair of variant names");
      const std::pair<std::string, std::string> pair{p[0].get<std::string>(), p[1].get<std::string>()};
      if (std::find(t.compare.begin(), t.compare.end(), pair) == t.compare.end()) t.compare.push_back(pair);
    }
  }
  if (c.contains("headline") && t.headline.empty()) {
    const Json& h = c["headline"];
    if (!h.is_array()) throw RuntimeError(file.string() + ": \"headline\" is " + DescribeValue(h) + ", not a list of metric names");
    for (const auto& m : h) {
      if (!m.is_string()) throw RuntimeError(file.string() + ": \"headline\" holds " + DescribeValue(m) + ", not a metric name");
      t.headline.push_back(m.get<std::string>());
    }
  }
  if (c.contains("efficiency") && t.efficiency.is_null()) {
    const Json& e = c["efficiency"];
    if (!e.is_object() || !e.contains("metric") || !e["metric"].is_string() || !e.contains("reference") ||
        !e["reference"].is_string() || !e.contains("fraction") || !e["fraction"].is_number())
      throw RuntimeError(file.string() + ": \"efficiency\" is " + DescribeValue(e) +
                         ", not {\"metric\": ..., \"reference\": ..., \"fraction\": ...}");
    t.efficiency = e;
  }
  if (c.contains("sweep_point")) {
    const Json& sp = c["sweep_point"];
    if (!sp.is_object() || !sp.contains("base") || !sp["base"].is_string())
      throw RuntimeError(file.string() + ": \"sweep_point\" is " + DescribeValue(sp) + ", not {\"base\": ..., \"values\": ...}");
    t.base_of[variant] = sp["base"].get<std::string>();
  }
}

// Adds one run folder's final values (and, for its variant's first complete run with a
// config.json, what ReadConfig takes from it) to the table; a run that is not complete goes to
// `incomplete` with the reason.
void ReadRun(const fs::path& sdir, const std::string& variant, RunTable& t, std::vector<std::string>& incomplete) {
  const fs::path summary = sdir / "summary.json";
  if (!fs::exists(summary)) {
    incomplete.push_back(sdir.string() + " (no summary.json)");
    return;
  }
  ++t.runs;
  const Json s = ReadSummary(summary.string());
  const std::string status = RunStatus(sdir.string());
  if (status != "complete") {
    incomplete.push_back(sdir.string() + " (" + status + ")");
    return;
  }
  if (std::find(t.variants.begin(), t.variants.end(), variant) == t.variants.end()) t.variants.push_back(variant);
  ++t.complete[variant];
  t.run_dirs[variant].push_back(sdir);
  for (auto it = s["final"].begin(); it != s["final"].end(); ++it) {
    if (!it.value().is_number()) continue;
    if (std::find(t.metric_order.begin(), t.metric_order.end(), it.key()) == t.metric_order.end())
      t.metric_order.push_back(it.key());
    t.values[variant][it.key()].push_back(it.value().get<double>());
    t.seeds[variant][it.key()].push_back(sdir.filename().string());
  }
  if (!t.refs.count(variant) && fs::exists(sdir / "config.json")) ReadConfig(sdir / "config.json", variant, t);
}

// One complete run's logged values of `metric` (metrics.csv; rows without it left out). A run
// without the file or the column gives an empty curve (it counts as not reaching the target).
Curve ReadCurve(const fs::path& run, const std::string& metric) {
  Curve c;
  c.seed = run.filename().string();
  const fs::path file = run / "metrics.csv";
  if (!fs::exists(file)) return c;
  const MetricsTable m = ReadMetricsCsv(file.string());
  size_t step = m.columns.size(), col = m.columns.size();
  for (size_t k = 0; k < m.columns.size(); ++k) {
    if (m.columns[k] == "step") step = k;
    if (m.columns[k] == metric) col = k;
  }
  if (step == m.columns.size() || col == m.columns.size()) return c;
  for (const auto& row : m.rows)
    if (!std::isnan(row[col]) && !std::isnan(row[step])) c.steps.push_back(row[step]), c.values.push_back(row[col]);
  return c;
}

// Reads every <variant>/seed-<k>/ folder of the experiment, variants and seeds in name order.
RunTable ReadRuns(const std::string& dir, std::vector<std::string>& incomplete) {
  RunTable t;
  for (const auto& vdir : SortedSubfolders(dir, "")) {
    const std::string variant = vdir.filename().string();
    for (const auto& sdir : SortedSubfolders(vdir, "seed-")) ReadRun(sdir, variant, t, incomplete);
  }
  return t;
}

// n, mean, sample standard deviation and the t-interval of one variant's final values of one
// metric, with the published figure where the variant declares one.
MetricStats ComputeStats(const std::string& v, const std::string& m, const std::vector<double>& xs,
                         const std::vector<Reference>& refs) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  MetricStats st;
  st.variant = v;
  st.metric = m;
  st.n = static_cast<int>(xs.size());
  for (double x : xs) st.mean += x;
  st.mean /= st.n;
  double ss = 0;
  for (double x : xs) ss += (x - st.mean) * (x - st.mean);
  st.std = st.n > 1 ? std::sqrt(ss / (st.n - 1)) : 0.0;
  st.ci_low = st.ci_high = nan;
  if (st.n > 1) {
    const double h = StudentT95(st.n - 1) * st.std / std::sqrt(static_cast<double>(st.n));
    st.ci_low = st.mean - h;
    st.ci_high = st.mean + h;
  }
  for (const auto& r : refs)
    if (r.metric == m) {
      st.has_reference = true;
      st.reference = r.value;
      st.source = r.source;
    }
  return st;
}

// One line of report.csv (commas in the source become semicolons).
std::string CsvLine(const MetricStats& st) {
  std::string src = st.source;
  std::replace(src.begin(), src.end(), ',', ';');
  return st.variant + "," + st.metric + "," + std::to_string(st.n) + "," + Num(st.mean) + "," + Num(st.std) + "," +
         Num(st.ci_low) + "," + Num(st.ci_high) + "," + (st.has_reference ? Num(st.reference) : "") + "," + src + "\n";
}

// The statistics of `variant` and `metric`; nullptr when that variant has no such metric.
const MetricStats* FindStats(const std::vector<MetricStats>& stats, const std::string& v, const std::string& m) {
  for (const auto& s : stats)
    if (s.variant == v && s.metric == m) return &s;
  return nullptr;
}

// The metrics report.md shows: the experiment's "headline" ones first in its order, then
// evaluation results, then the rest.
std::vector<std::string> HeadlineMetrics(const RunTable& t) {
  std::vector<std::string> head;
  for (const auto& m : t.metric_order)
    if (Headline(m)) head.push_back(m);
  auto rank = [&](const std::string& m) {
    const auto it = std::find(t.headline.begin(), t.headline.end(), m);
    if (it != t.headline.end()) return static_cast<int>(it - t.headline.begin());
    return static_cast<int>(t.headline.size()) + (m.rfind("eval/", 0) == 0 ? 0 : 1);
  };
  std::stable_sort(head.begin(), head.end(), [&](const std::string& x, const std::string& y) { return rank(x) < rank(y); });
  return head;
}

// The Markdown table: one row per headline metric (evaluation results first), one column per
// variant, each cell "mean ± std [95 % CI]" and the paper's figure where declared.
std::string MarkdownTable(RunTable& t, const std::vector<MetricStats>& stats) {
  const std::vector<std::string> head = HeadlineMetrics(t);
  std::string md = "| metric |";
  for (const auto& v : t.variants) md += " " + v + " |";
  md += "\n|---|";
  for (size_t k = 0; k < t.variants.size(); ++k) md += "---|";
  md += "\n| runs |";
  for (const auto& v : t.variants) md += " " + std::to_string(t.complete[v]) + " |";  // metrics may differ by variant
  md += "\n";
  for (const auto& m : head) {
    md += "| " + m + " |";
    for (const auto& v : t.variants) {
      const MetricStats* s = FindStats(stats, v, m);
      if (!s) {
        md += " |";
        continue;
      }
      md += " " + Num(s->mean) + " ± " + Num(s->std);
      if (s->n > 1) md += " [" + Num(s->ci_low) + ", " + Num(s->ci_high) + "]";
      if (s->has_reference) md += "; *paper " + Num(s->reference) + "*";
      md += " |";
    }
    md += "\n";
  }
  return md;
}

// The text of report.md: title, the table, the published figures, the runs left out.
std::string Markdown(const std::string& name, RunTable& t, const ReportResult& out) {
  std::string md = "# " + name + "\n\n";
  md += "Final values over seeds: mean ± standard deviation [95 % confidence interval of the mean] (n runs).";
  md += " Where the experiment declares a published figure it follows as *paper*.\n\n";
  md += MarkdownTable(t, out.stats);
  if (!out.comparisons.empty()) md += "\n" + CompareMarkdown(out.comparisons);
  if (!out.efficiency_markdown.empty()) md += "\n" + out.efficiency_markdown;
  bool any_ref = false;
  for (const auto& s : out.stats) any_ref = any_ref || s.has_reference;
  if (any_ref) {
    md += "\nPublished figures:\n\n";
    for (const auto& s : out.stats)
      if (s.has_reference) md += "- " + s.variant + ", " + s.metric + ": " + Num(s.reference) + " (" + s.source + ")\n";
  }
  if (!out.incomplete.empty()) {
    md += "\nLeft out (not complete):\n\n";
    for (const auto& r : out.incomplete) md += "- " + r + "\n";
  }
  md += "\nEvery metric: `report.csv`";
  if (!out.comparisons.empty()) md += "; the comparisons: `report_compare.csv`";
  md += ". Learning curves: `plots/` (scripts/plot).\n";
  return md;
}

}  // namespace

ReportResult WriteReport(const std::string& dir) {
  if (!fs::is_directory(dir)) throw RuntimeError("no experiment folder at " + dir);
  ReportResult out;
  RunTable t = ReadRuns(dir, out.incomplete);
  if (t.runs == 0 && out.incomplete.empty())
    throw RuntimeError(dir + " holds no runs (<variant>/seed-<k>/summary.json)");

  std::string csv = "variant,metric,n,mean,std,ci95_low,ci95_high,reference,source\n";
  for (const auto& v : t.variants) {
    for (const auto& m : t.metric_order) {
      auto it = t.values[v].find(m);
      if (it == t.values[v].end()) continue;
      out.stats.push_back(ComputeStats(v, m, it->second, t.refs[v]));
      const auto& seeds = t.seeds[v][m];
      for (size_t k = 0; k < seeds.size(); ++k) out.stats.back().by_seed.emplace_back(seeds[k], it->second[k]);
      csv += CsvLine(out.stats.back());
    }
  }

  if (!t.compare.empty()) {
    // The evaluation metrics (the training window's when nothing was evaluated): what a pair is
    // compared on; the losses and the bonuses' own statistics are not results.
    std::vector<std::string> metrics, eval;
    for (const auto& m : HeadlineMetrics(t)) (m.rfind("eval/", 0) == 0 ? eval : metrics).push_back(m);
    out.comparisons = ComparePairs(t.compare, t.variants, t.base_of, out.stats, eval.empty() ? metrics : eval);
  }
  std::string efficiency_csv;
  if (!t.efficiency.is_null()) {
    const std::string metric = t.efficiency["metric"].get<std::string>();
    std::map<std::string, std::vector<Curve>> curves;
    for (const auto& [variant, dirs] : t.run_dirs)
      for (const fs::path& d : dirs) curves[variant].push_back(ReadCurve(d, metric));
    const EfficiencyTable eff = MeasureEfficiency(metric, t.efficiency["reference"].get<std::string>(),
                                                  t.efficiency["fraction"].get<double>(), curves, t.variants);
    out.efficiency_markdown = EfficiencyMarkdown(eff);
    if (eff.problem.empty()) efficiency_csv = EfficiencyCsv(eff);
  }
  out.markdown = Markdown(fs::path(dir).filename().string(), t, out);
  out.markdown_path = (fs::path(dir) / "report.md").string();
  out.csv_path = (fs::path(dir) / "report.csv").string();
  WriteFileAtomic(out.markdown_path, out.markdown);
  WriteFileAtomic(out.csv_path, csv);
  if (!t.compare.empty()) {
    out.compare_csv_path = (fs::path(dir) / "report_compare.csv").string();
    WriteFileAtomic(out.compare_csv_path, CompareCsv(out.comparisons));
  }
  if (!efficiency_csv.empty()) WriteFileAtomic((fs::path(dir) / "report_efficiency.csv").string(), efficiency_csv);
  return out;
}

}  // namespace infobot::runner
