// runner/compare.cpp — see compare.h.
#include "runner/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/error.h"

namespace infobot::runner {

namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// The continued fraction of I_x(a, b) (without its prefactor x^a (1 - x)^b / (a B(a, b))):
// 1 / (1 + d1 / (1 + d2 / (1 + ...))) with
//   d(2m + 1) = -(a + m)(a + b + m) x / ((a + 2m)(a + 2m + 1)),  d(2m) = m (b - m) x / ((a + 2m - 1)(a + 2m)),
// evaluated front to back by the modified Lentz method. It converges fast for
// x < (a + 1) / (a + b + 2), in about sqrt(max(a, b)) terms.
double BetaFraction(double a, double b, double x) {
  const double tiny = 1e-300, eps = 1e-15;
  auto guard = [&](double v) { return std::fabs(v) < tiny ? tiny : v; };
  double c = 1.0;
  double d = 1.0 / guard(1.0 - (a + b) * x / (a + 1.0));  // the first term, d1
  double f = d;
  for (int m = 1; m <= 100000; ++m) {
    const double even = m * (b - m) * x / ((a + 2.0 * m - 1.0) * (a + 2.0 * m));
    d = 1.0 / guard(1.0 + even * d);
    c = guard(1.0 + even / c);
    f *= d * c;
    const double odd = -(a + m) * (a + b + m) * x / ((a + 2.0 * m) * (a + 2.0 * m + 1.0));
    d = 1.0 / guard(1.0 + odd * d);
    c = guard(1.0 + odd / c);
    const double step = d * c;
    f *= step;
    if (std::fabs(step - 1.0) < eps) break;
  }
  return f;
}

std::string Num(double v) {
  if (std::isnan(v)) return "";
  char b[32];
  std::snprintf(b, sizeof(b), "%.4g", v);
  return b;
}

// The statistics of `variant` and `metric`; nullptr when that variant has no such metric.
const MetricStats* Find(const std::vector<MetricStats>& stats, const std::string& variant, const std::string& metric) {
  for (const auto& s : stats)
    if (s.variant == variant && s.metric == metric) return &s;
  return nullptr;
}

// What a pair's name stands for on one metric: the variant of that name, else the swept
// variant's point with the highest mean (nullptr when none has the metric).
const MetricStats* Resolve(const std::string& name, const std::string& metric, const std::vector<std::string>& variants,
                           const std::map<std::string, std::string>& base_of, const std::vector<MetricStats>& stats) {
  if (std::find(variants.begin(), variants.end(), name) != variants.end()) return Find(stats, name, metric);
  const MetricStats* best = nullptr;
  for (const auto& [variant, base] : base_of)
    if (base == name)
      if (const MetricStats* s = Find(stats, variant, metric); s && (!best || s->mean > best->mean)) best = s;
  return best;
}

// One side's cell: "mean ± std (n)", or "no runs".
std::string Side(const std::string& name, const std::string& variant, int n, double mean, double std) {
  const std::string who = variant.empty() || variant == name ? name : name + " → " + variant;
  if (n == 0) return who + ": no runs";
  return who + ": " + Num(mean) + " ± " + Num(std) + " (" + std::to_string(n) + ")";
}

// A statistic's Markdown cell: "n < 2" without enough runs, "–" when undefined.
std::string Cell(const Comparison& c, double v) {
  if (c.separate == "n < 2") return "n < 2";
  return std::isnan(v) ? "–" : Num(v);
}

}  // namespace

double RegularizedIncompleteBeta(double a, double b, double x) {
  INFOBOT_CHECK(a > 0 && b > 0 && x >= 0 && x <= 1);
  if (x == 0 || x == 1) return x;
  // Far out the fraction converges slowly: I_x(a, b) = 1 - I_(1-x)(b, a) brings x below the mean.
  if (x > (a + 1.0) / (a + b + 2.0)) return 1.0 - RegularizedIncompleteBeta(b, a, 1.0 - x);
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  return std::exp(log_front) * BetaFraction(a, b, x) / a;
}

double StudentTTwoSided(double t, double dof) {
  INFOBOT_CHECK(dof > 0 && !std::isnan(t));
  if (std::isinf(t)) return 0.0;
  // P(|T| >= |t|) = I_(dof / (dof + t^2))(dof / 2, 1 / 2).
  return RegularizedIncompleteBeta(dof / 2.0, 0.5, dof / (dof + t * t));
}

Comparison Welch(const MetricStats& a, const MetricStats& b) {
  Comparison c;
  c.metric = a.metric;
  c.a_n = a.n;
  c.b_n = b.n;
  c.a_mean = a.mean;
  c.a_std = a.std;
  c.b_mean = b.mean;
  c.b_std = b.std;
  if (a.n < 2 || b.n < 2) {
    c.diff = c.t = c.dof = c.p = kNaN;
    c.separate = "n < 2";
    return c;
  }
  c.diff = a.mean - b.mean;
  const double va = a.std * a.std / a.n, vb = b.std * b.std / b.n;
  if (va + vb == 0) {
    c.t = c.diff == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), c.diff);
    c.dof = kNaN;
    c.p = c.diff == 0 ? 1.0 : 0.0;
  } else {
    c.t = c.diff / std::sqrt(va + vb);
    c.dof = (va + vb) * (va + vb) / (va * va / (a.n - 1) + vb * vb / (b.n - 1));
    c.p = StudentTTwoSided(c.t, c.dof);
  }
  c.separate = a.ci_high < b.ci_low || b.ci_high < a.ci_low ? "yes" : "no";
  return c;
}

void PairBySeed(const MetricStats& a, const MetricStats& b, Comparison* c) {
  std::vector<double> d;
  for (const auto& [seed, va] : a.by_seed)
    for (const auto& [seed_b, vb] : b.by_seed)
      if (seed == seed_b) d.push_back(va - vb);
  c->pairs = static_cast<int>(d.size());
  if (d.size() < 2) {
    c->paired_diff = d.size() == 1 ? d[0] : kNaN;
    c->paired_low = c->paired_high = kNaN;
    c->paired_nonzero = "n < 2";
    return;
  }
  double mean = 0, ss = 0;
  for (double x : d) mean += x;
  mean /= static_cast<double>(d.size());
  for (double x : d) ss += (x - mean) * (x - mean);
  const double half = StudentT95(c->pairs - 1) * std::sqrt(ss / (c->pairs - 1)) / std::sqrt(static_cast<double>(c->pairs));
  c->paired_diff = mean;
  c->paired_low = mean - half;
  c->paired_high = mean + half;
  c->paired_nonzero = c->paired_low > 0 || c->paired_high < 0 ? "yes" : "no";
}

std::vector<Comparison> ComparePairs(const std::vector<std::pair<std::string, std::string>>& pairs,
                                     const std::vector<std::string>& variants,
                                     const std::map<std::string, std::string>& base_of,
                                     const std::vector<MetricStats>& stats, const std::vector<std::string>& metrics) {
  std::vector<Comparison> rows;
  for (const auto& [a, b] : pairs)
    for (const std::string& m : metrics) {
      MetricStats none;
      none.metric = m;
      const MetricStats* sa = Resolve(a, m, variants, base_of, stats);
      const MetricStats* sb = Resolve(b, m, variants, base_of, stats);
      if (!sa && !sb) continue;  // a metric neither side reports (another bonus's statistics)
      Comparison c = Welch(sa ? *sa : none, sb ? *sb : none);
      PairBySeed(sa ? *sa : none, sb ? *sb : none, &c);
      c.a = a;
      c.b = b;
      c.a_variant = sa ? sa->variant : "";
      c.b_variant = sb ? sb->variant : "";
      rows.push_back(c);
    }
  return rows;
}

std::string CompareMarkdown(const std::vector<Comparison>& rows) {
  std::string md = "## Comparisons\n\n";
  md += "Welch's t-test on the final values (two-sided p); *CIs apart*: the two 95 % intervals above do not";
  md += " overlap. *Paired*: the mean of a − b over the seeds both ran (a seed's runs share their evaluation";
  md += " episodes) with its 95 % interval [low, high] and the number of pairs; *≠ 0*: that interval excludes 0.";
  md += " A swept variant stands for its point with the highest mean of that metric (→).\n\n";
  md += "| metric | a: mean ± std (n) | b: mean ± std (n) | a − b | t | dof | p | CIs apart | paired a − b [95 % CI] (pairs) | ≠ 0 |\n";
  md += "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const Comparison& c : rows) {
    std::string paired = c.pairs == 0 ? "no pairs" : Num(c.paired_diff);
    if (c.pairs >= 2) paired += " [" + Num(c.paired_low) + ", " + Num(c.paired_high) + "]";
    if (c.pairs > 0) paired += " (" + std::to_string(c.pairs) + ")";
    md += "| " + c.metric + " | " + Side(c.a, c.a_variant, c.a_n, c.a_mean, c.a_std) + " | " +
          Side(c.b, c.b_variant, c.b_n, c.b_mean, c.b_std) + " | " + Cell(c, c.diff) + " | " + Cell(c, c.t) + " | " +
          Cell(c, c.dof) + " | " + Cell(c, c.p) + " | " + c.separate + " | " + paired + " | " + c.paired_nonzero + " |\n";
  }
  return md;
}

std::string CompareCsv(const std::vector<Comparison>& rows) {
  std::string csv =
      "a,b,metric,a_variant,b_variant,a_n,a_mean,a_std,b_n,b_mean,b_std,diff,t,dof,p,ci_separate,pairs,paired_diff,"
      "paired_low,paired_high,paired_nonzero\n";
  for (const Comparison& c : rows) {
    const bool a_runs = c.a_n > 0, b_runs = c.b_n > 0;
    csv += c.a + "," + c.b + "," + c.metric + "," + c.a_variant + "," + c.b_variant + "," + std::to_string(c.a_n) +
           "," + (a_runs ? Num(c.a_mean) + "," + Num(c.a_std) : std::string(",")) + "," + std::to_string(c.b_n) + "," +
           (b_runs ? Num(c.b_mean) + "," + Num(c.b_std) : std::string(",")) + "," + Num(c.diff) + "," + Num(c.t) + "," +
           Num(c.dof) + "," + Num(c.p) + "," + c.separate + "," + std::to_string(c.pairs) + "," + Num(c.paired_diff) + "," +
           Num(c.paired_low) + "," + Num(c.paired_high) + "," + c.paired_nonzero + "\n";
  }
  return csv;
}

}  // namespace infobot::runner
