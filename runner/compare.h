// runner/compare.h — the report's pairwise comparisons (the experiment's "compare"): Welch's t-test
// on two variants' final values, and the Student t distribution it needs.
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "runner/report.h"

namespace infobot::runner {

// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and 0 <= x <= 1 (its
// continued fraction, evaluated by the modified Lentz method).
double RegularizedIncompleteBeta(double a, double b, double x);

// P(|T| >= |t|) for Student's t with `dof` > 0 degrees of freedom (dof need not be an integer);
// 0 for an infinite t.
double StudentTTwoSided(double t, double dof);

// Welch's test of `a` against `b` into a Comparison (its names and variants left empty). With
// n < 2 on either side the statistics are NaN and `separate` is "n < 2". Two constant samples
// (both stds 0) give t = 0 and p = 1 when their means are equal, t = ±inf and p = 0 otherwise,
// and a NaN dof.
Comparison Welch(const MetricStats& a, const MetricStats& b);

// The seed-paired difference of `a` against `b` (MetricStats::by_seed, matched by seed folder)
// into c's paired_* fields.
void PairBySeed(const MetricStats& a, const MetricStats& b, Comparison* c);

// Every pair on every metric of `metrics`, in that order. A pair's name is a variant of
// `variants` (the report's, with complete runs), else a swept variant: the variants whose
// `base_of` it is, of which the one with the highest mean of the metric stands for it.
std::vector<Comparison> ComparePairs(const std::vector<std::pair<std::string, std::string>>& pairs,
                                     const std::vector<std::string>& variants,
                                     const std::map<std::string, std::string>& base_of,
                                     const std::vector<MetricStats>& stats, const std::vector<std::string>& metrics);

// The "Comparisons" section of report.md, and report_compare.csv.
std::string CompareMarkdown(const std::vector<Comparison>& rows);
std::string CompareCsv(const std::vector<Comparison>& rows);

}  // namespace infobot::runner
