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

}  // namespace

ReportResult WriteReport(const std::string& dir) {
  if (!fs::is_directory(dir)) throw RuntimeError("no experiment folder at " + dir);
  // variant -> metric -> values; metric order as first seen.
  std::map<std::string, std::map<std::string, std::vector<double>>> values;
  std::map<std::string, std::vector<std::pair<std::string, std::pair<double, std::string>>>> refs;
  std::vector<std::string> variants, metric_order;
  ReportResult out;
  int runs = 0;
  std::map<std::string, int> complete;  // complete runs per variant
  std::vector<fs::path> variant_dirs;
  for (const auto& v : fs::directory_iterator(dir))
    if (v.is_directory()) variant_dirs.push_back(v.path());
  std::sort(variant_dirs.begin(), variant_dirs.end());
  for (const auto& vdir : variant_dirs) {
    std::vector<fs::path> seeds;
    for (const auto& s : fs::directory_iterator(vdir))
      if (s.is_directory() && s.path().filename().string().rfind("seed-", 0) == 0) seeds.push_back(s.path());
    std::sort(seeds.begin(), seeds.end());
    const std::string variant = vdir.filename().string();
    for (const auto& sdir : seeds) {
      const fs::path summary = sdir / "summary.json";
      if (!fs::exists(summary)) {
        out.incomplete.push_back(sdir.string() + " (no summary.json)");
        continue;
      }
      ++runs;
      const Json s = ParseJson(ReadFile(summary.string()), summary.string());
      if (s.value("status", "") != "complete") {
        out.incomplete.push_back(sdir.string() + " (" + s.value("status", "?") + ")");
        continue;
      }
      if (std::find(variants.begin(), variants.end(), variant) == variants.end()) variants.push_back(variant);
      ++complete[variant];
      for (auto it = s["final"].begin(); it != s["final"].end(); ++it) {
        if (!it.value().is_number()) continue;
        if (std::find(metric_order.begin(), metric_order.end(), it.key()) == metric_order.end())
          metric_order.push_back(it.key());
        values[variant][it.key()].push_back(it.value().get<double>());
      }
      if (!refs.count(variant) && fs::exists(sdir / "config.json")) {
        const Json c = ParseJson(ReadFile((sdir / "config.json").string()), (sdir / "config.json").string());
        auto& list = refs[variant];
        if (c.contains("reference"))
          for (const auto& r : c["reference"]) list.push_back({r["metric"], {r["value"].get<double>(), r["source"]}});
      }
    }
  }
  if (runs == 0 && out.incomplete.empty()) throw RuntimeError(dir + " holds no runs (<variant>/seed-<k>/summary.json)");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::string csv = "variant,metric,n,mean,std,ci95_low,ci95_high,reference,source\n";
  for (const auto& v : variants) {
    for (const auto& m : metric_order) {
      auto it = values[v].find(m);
      if (it == values[v].end()) continue;
      const auto& xs = it->second;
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
      for (const auto& r : refs[v])
        if (r.first == m) {
          st.has_reference = true;
          st.reference = r.second.first;
          st.source = r.second.second;
        }
      std::string src = st.source;
      std::replace(src.begin(), src.end(), ',', ';');
      csv += v + "," + m + "," + std::to_string(st.n) + "," + Num(st.mean) + "," + Num(st.std) + "," + Num(st.ci_low) +
             "," + Num(st.ci_high) + "," + (st.has_reference ? Num(st.reference) : "") + "," + src + "\n";
      out.stats.push_back(st);
    }
  }

  const std::string name = fs::path(dir).filename().string();
  std::string md = "# " + name + "\n\n";
  std::vector<std::string> head;
  for (const auto& m : metric_order)
    if (Headline(m)) head.push_back(m);
  auto find = [&](const std::string& v, const std::string& m) -> const MetricStats* {
    for (const auto& s : out.stats)
      if (s.variant == v && s.metric == m) return &s;
    return nullptr;
  };
  md += "Final values over seeds: mean ± standard deviation [95 % confidence interval of the mean] (n runs).";
  md += " Where the experiment declares a published figure it follows as *paper*.\n\n";
  // One row per headline metric (evaluation results first), one column per variant.
  std::stable_sort(head.begin(), head.end(), [](const std::string& x, const std::string& y) {
    return (x.rfind("eval/", 0) == 0) > (y.rfind("eval/", 0) == 0);
  });
  md += "| metric |";
  for (const auto& v : variants) md += " " + v + " |";
  md += "\n|---|";
  for (size_t k = 0; k < variants.size(); ++k) md += "---|";
  md += "\n| runs |";
  for (const auto& v : variants) md += " " + std::to_string(complete[v]) + " |";  // metrics may differ by variant
  md += "\n";
  for (const auto& m : head) {
    md += "| " + m + " |";
    for (const auto& v : variants) {
      const MetricStats* s = find(v, m);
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
  md += "\nEvery metric: `report.csv`. Learning curves: `plots/` (scripts/plot).\n";
  out.markdown = md;
  out.markdown_path = (fs::path(dir) / "report.md").string();
  out.csv_path = (fs::path(dir) / "report.csv").string();
  WriteFileAtomic(out.markdown_path, md);
  WriteFileAtomic(out.csv_path, csv);
  return out;
}

}  // namespace infobot::runner
