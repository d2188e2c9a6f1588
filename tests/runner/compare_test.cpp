// tests/runner/compare_test.cpp — the t distribution against closed forms and published quantiles,
// and Welch's test against a hand-computed pair.
#include "runner/compare.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

using namespace infobot;
using namespace infobot::runner;

namespace {
// The statistics report.cpp computes for these final values (mean, sample std, t-interval).
MetricStats Stats(const std::string& variant, const std::vector<double>& xs) {
  MetricStats s;
  s.variant = variant;
  s.metric = "success";
  s.n = static_cast<int>(xs.size());
  for (double x : xs) s.mean += x;
  s.mean /= s.n;
  double ss = 0;
  for (double x : xs) ss += (x - s.mean) * (x - s.mean);
  s.std = s.n > 1 ? std::sqrt(ss / (s.n - 1)) : 0.0;
  s.ci_low = s.ci_high = std::numeric_limits<double>::quiet_NaN();
  if (s.n > 1) {
    const double h = StudentT95(s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
    s.ci_low = s.mean - h;
    s.ci_high = s.mean + h;
  }
  return s;
}
}  // namespace

TEST_CASE("the regularized incomplete beta function against its closed forms", "[compare]") {
  for (double x : {0.0, 0.05, 0.3, 0.5, 0.77, 0.999, 1.0}) {
    INFO("x = " << x);
    CHECK(RegularizedIncompleteBeta(1, 1, x) == Approx(x).margin(1e-14));
    CHECK(RegularizedIncompleteBeta(3.5, 1, x) == Approx(std::pow(x, 3.5)).margin(1e-13));
    CHECK(RegularizedIncompleteBeta(1, 2.5, x) == Approx(1 - std::pow(1 - x, 2.5)).margin(1e-13));
    // I_x(a, b) = 1 - I_(1-x)(b, a), on both sides of the switch point.
    CHECK(RegularizedIncompleteBeta(2, 7, x) == Approx(1 - RegularizedIncompleteBeta(7, 2, 1 - x)).margin(1e-13));
  }
  CHECK(RegularizedIncompleteBeta(7, 7, 0.5) == Approx(0.5).margin(1e-14));
  CHECK(RegularizedIncompleteBeta(500, 500, 0.5) == Approx(0.5).margin(1e-12));
  // I_x(2, 2) = 3x^2 - 2x^3.
  CHECK(RegularizedIncompleteBeta(2, 2, 0.2) == Approx(3 * 0.04 - 2 * 0.008).margin(1e-14));
}

TEST_CASE("two-sided Student t p-values: closed forms and published quantiles", "[compare]") {
  // Table quantiles: t(0.975) for 10 and 1 degrees of freedom; the normal's 1.96 at a huge dof.
  // The reference values are the integral of the density (Simpson, 200000 intervals).
  CHECK(StudentTTwoSided(2.228, 10) == Approx(0.0500118).margin(1e-6));
  CHECK(StudentTTwoSided(1.96, 1e6) == Approx(0.0499961).margin(1e-6));
  CHECK(StudentTTwoSided(12.706, 1) == Approx(0.0500008).margin(1e-6));
  CHECK(StudentTTwoSided(0, 10) == 1.0);
  CHECK(StudentTTwoSided(0, 0.5) == 1.0);
  CHECK(StudentTTwoSided(std::numeric_limits<double>::infinity(), 3) == 0.0);
  const double pi = std::acos(-1.0);
  for (double t : {0.1, 0.5, 1.0, 3.0, 40.0}) {
    INFO("t = " << t);
    // dof 1 is Cauchy's distribution, dof 2 has its own closed form.
    CHECK(StudentTTwoSided(t, 1) == Approx(1 - 2 / pi * std::atan(t)).margin(1e-12));
    CHECK(StudentTTwoSided(t, 2) == Approx(1 - t / std::sqrt(t * t + 2)).margin(1e-12));
    CHECK(StudentTTwoSided(-t, 7.5) == StudentTTwoSided(t, 7.5));  // two-sided: symmetric
  }
  // Monotone in t and dof: a table quantile's p at every dof of StudentT95's table.
  for (int dof : {2, 3, 5, 20, 30}) CHECK(StudentTTwoSided(StudentT95(dof), dof) == Approx(0.05).margin(2e-4));
}

TEST_CASE("Welch's test: statistic, Welch-Satterthwaite dof, p and the intervals", "[compare]") {
  // a: 0.2, 0.4, 0.9 (mean 0.5, var 0.13); b: 0.1, 0.2, 0.3 (mean 0.2, var 0.01).
  // t = 0.3 / sqrt(0.14 / 3) = 1.38873, dof = (0.14/3)^2 / ((0.13/3)^2/2 + (0.01/3)^2/2) = 2.30588,
  // p = 0.283834 (the density's integral).
  const Comparison c = Welch(Stats("a", {0.2, 0.4, 0.9}), Stats("b", {0.1, 0.2, 0.3}));
  CHECK(c.diff == Approx(0.3));
  CHECK(c.t == Approx(1.3887301));
  CHECK(c.dof == Approx(2.3058824));
  CHECK(c.p == Approx(0.283834).margin(1e-5));
  CHECK(c.separate == "no");  // a's interval [-0.40, 1.40] holds b's
  CHECK(c.a_n == 3);
  CHECK(c.b_std == Approx(0.1));
  // Far apart: the intervals separate, and b - a is the same test mirrored.
  const Comparison far = Welch(Stats("a", {10, 10.1, 9.9, 10.2}), Stats("b", {0.2, 0.4, 0.9}));
  CHECK(far.separate == "yes");
  CHECK(far.p < 1e-3);
  const Comparison mirrored = Welch(Stats("b", {0.2, 0.4, 0.9}), Stats("a", {10, 10.1, 9.9, 10.2}));
  CHECK(mirrored.t == Approx(-far.t));
  CHECK(mirrored.p == Approx(far.p));
  // Fewer than two runs on a side: no statistics.
  const Comparison one = Welch(Stats("a", {0.7}), Stats("b", {0.1, 0.2}));
  CHECK(one.separate == "n < 2");
  CHECK(std::isnan(one.t));
  CHECK(std::isnan(one.p));
  // Constant samples: equal means give p = 1, distinct ones p = 0 (and no dof either way).
  const Comparison same = Welch(Stats("a", {1, 1}), Stats("b", {1, 1, 1}));
  CHECK(same.t == 0);
  CHECK(same.p == 1);
  CHECK(std::isnan(same.dof));
  const Comparison apart = Welch(Stats("a", {1, 1}), Stats("b", {2, 2}));
  CHECK(std::isinf(apart.t));
  CHECK(apart.t < 0);
  CHECK(apart.p == 0);
  CHECK(apart.separate == "yes");
  // One constant side: the dof is the other side's n - 1.
  CHECK(Welch(Stats("a", {1, 1, 1}), Stats("b", {0.1, 0.2, 0.3, 0.5})).dof == Approx(3));
}

TEST_CASE("compare pairs: exact variants, a swept variant's best point, and missing runs", "[compare]") {
  const std::vector<MetricStats> stats = {Stats("infobot", {0.2, 0.4, 0.9}), Stats("icm.beta-0.1", {0.0, 0.1}),
                                          Stats("icm.beta-0.01", {0.6, 0.8})};
  const std::map<std::string, std::string> base_of = {{"icm.beta-0.1", "icm"}, {"icm.beta-0.01", "icm"}};
  const std::vector<std::string> variants = {"infobot", "icm.beta-0.1", "icm.beta-0.01"};
  const auto rows = ComparePairs({{"infobot", "icm"}, {"infobot", "count"}, {"icm.beta-0.1", "infobot"}}, variants,
                                 base_of, stats, {"success"});
  REQUIRE(rows.size() == 3);
  CHECK(rows[0].b_variant == "icm.beta-0.01");  // the highest mean of the sweep's points
  CHECK(rows[0].b_mean == Approx(0.7));
  CHECK(rows[0].diff == Approx(-0.2));
  CHECK(rows[1].b_variant.empty());  // no runs at all
  CHECK(rows[1].b_n == 0);
  CHECK(rows[1].separate == "n < 2");
  CHECK(rows[2].a_variant == "icm.beta-0.1");  // a point named exactly
  const std::string md = CompareMarkdown(rows);
  CHECK_THAT(md,
             Catch::Contains("| success | infobot: 0.5 ± 0.3606 (3) | icm → icm.beta-0.01: 0.7 ± 0.1414 (2) | -0.2 |"));
  CHECK_THAT(md, Catch::Contains("| count: no runs | n < 2 | n < 2 | n < 2 | n < 2 | n < 2 | no pairs | n < 2 |"));
  const std::string csv = CompareCsv(rows);
  CHECK_THAT(csv, Catch::StartsWith("a,b,metric,a_variant,b_variant,a_n,a_mean,a_std,b_n,b_mean,b_std,diff,t,dof,p,"
                                    "ci_separate,pairs,paired_diff,paired_low,paired_high,paired_nonzero\n"));
  CHECK_THAT(csv, Catch::Contains("\ninfobot,count,success,infobot,,3,0.5,0.3606,0,,,,,,,n < 2,0,,,,n < 2\n"));
}

namespace {
MetricStats Seeded(const std::string& variant, const std::vector<std::pair<std::string, double>>& runs) {
  std::vector<double> xs;
  for (const auto& r : runs) xs.push_back(r.second);
  MetricStats s = Stats(variant, xs);
  s.by_seed = runs;
  return s;
}
}  // namespace

TEST_CASE("compare paired: the seeds both sides ran, the mean difference and its t-interval by hand", "[compare]") {
  // Seeds 0..3 on a, 0..2 and 5 on b: pairs on 0, 1, 2 with differences 0.1, 0.3, 0.2.
  const MetricStats a = Seeded("a", {{"seed-0", 0.5}, {"seed-1", 0.9}, {"seed-2", 0.4}, {"seed-3", 0.0}});
  const MetricStats b = Seeded("b", {{"seed-0", 0.4}, {"seed-1", 0.6}, {"seed-2", 0.2}, {"seed-5", 1.0}});
  Comparison c;
  PairBySeed(a, b, &c);
  CHECK(c.pairs == 3);
  CHECK(c.paired_diff == Approx(0.2));
  // std of {0.1, 0.3, 0.2} = 0.1; half-width t(0.975, 2) * 0.1 / sqrt(3) = 4.303 * 0.05774 = 0.2484.
  CHECK(c.paired_low == Approx(0.2 - 4.303 * 0.1 / std::sqrt(3.0)));
  CHECK(c.paired_high == Approx(0.2 + 4.303 * 0.1 / std::sqrt(3.0)));
  CHECK(c.paired_nonzero == "no");
  // Differences that agree in every seed separate though the sides' own spreads overlap.
  const MetricStats x = Seeded("x", {{"seed-0", 0.10}, {"seed-1", 0.50}, {"seed-2", 0.90}});
  const MetricStats y = Seeded("y", {{"seed-0", 0.05}, {"seed-1", 0.46}, {"seed-2", 0.84}});
  Comparison d = Welch(x, y);
  PairBySeed(x, y, &d);
  CHECK(d.separate == "no");
  CHECK(d.paired_nonzero == "yes");
  CHECK(d.paired_diff == Approx(0.05));
  // One pair: its difference, no interval.
  Comparison e;
  PairBySeed(Seeded("p", {{"seed-0", 1.0}}), Seeded("q", {{"seed-0", 0.25}}), &e);
  CHECK(e.pairs == 1);
  CHECK(e.paired_diff == Approx(0.75));
  CHECK(std::isnan(e.paired_low));
  CHECK(e.paired_nonzero == "n < 2");
  const auto rows = ComparePairs({{"x", "y"}}, {"x", "y"}, {}, {x, y}, {"success"});
  REQUIRE(rows.size() == 1);
  CHECK(rows[0].pairs == 3);
  CHECK_THAT(CompareMarkdown(rows), Catch::Contains("| 0.05 [0.02516, 0.07484] (3) | yes |"));
}
