// tests/runner/report_test.cpp — the report's statistics against hand-computed values, the
// metrics files' resume cut (including a torn last line), and atomic writes.
#include "runner/report.h"
#include "runner/efficiency.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <fstream>

#include "runner/compare.h"
#include "runner/run_files.h"
#include "tests/runner/temp_dir.h"

using namespace infobot;
using namespace infobot::runner;
namespace fs = std::filesystem;

namespace {

using testing::TempDir;

void Summary(const fs::path& dir, const std::string& status, const Json& final_values) {
  fs::create_directories(dir);
  WriteFileAtomic((dir / "summary.json").string(), Json{{"status", status}, {"final", final_values}}.dump());
}

}  // namespace

TEST_CASE("report: mean, sample std and the t-interval over seeds, with references", "[report]") {
  const fs::path root = TempDir("report") / "exp";
  // Variant a: success 0.2, 0.4, 0.9 -> mean 0.5, std sqrt(((.3)^2 + (.1)^2 + (.4)^2) / 2) = sqrt(0.13).
  Summary(root / "a" / "seed-0", "complete", {{"success", 0.2}, {"return", 1.0}});
  Summary(root / "a" / "seed-1", "complete", {{"success", 0.4}, {"return", 2.0}});
  Summary(root / "a" / "seed-2", "complete", {{"success", 0.9}, {"return", 3.0}});
  WriteFileAtomic((root / "a" / "seed-0" / "config.json").string(),
                  Json{{"reference", {{{"metric", "success"}, {"value", 0.81}, {"source", "InfoBot Table 2"}}}}}.dump());
  // Variant b: one complete run (no interval) and one interrupted run (left out).
  Summary(root / "b" / "seed-0", "complete", {{"success", 0.7}});
  Summary(root / "b" / "seed-1", "interrupted", {{"success", 0.0}});
  // Variant c reports other metrics than a (a random-policy variant has no KL): its runs still count.
  Summary(root / "c" / "seed-0", "complete", {{"return", 5.0}});
  const ReportResult r = WriteReport(root.string());
  const MetricStats* a = nullptr;
  const MetricStats* b = nullptr;
  for (const auto& s : r.stats) {
    if (s.variant == "a" && s.metric == "success") a = &s;
    if (s.variant == "b" && s.metric == "success") b = &s;
  }
  REQUIRE(a);
  REQUIRE(b);
  CHECK(a->n == 3);
  CHECK(a->mean == Approx(0.5));
  CHECK(a->std == Approx(std::sqrt(0.13)));
  const double half = 4.303 * std::sqrt(0.13) / std::sqrt(3.0);
  CHECK(a->ci_low == Approx(0.5 - half));
  CHECK(a->ci_high == Approx(0.5 + half));
  CHECK(a->has_reference);
  CHECK(a->reference == 0.81);
  CHECK(a->source == "InfoBot Table 2");
  CHECK(b->n == 1);
  CHECK(b->mean == 0.7);
  CHECK(std::isnan(b->ci_low));
  REQUIRE(r.incomplete.size() == 1);
  CHECK_THAT(r.incomplete[0], Catch::Contains("seed-1 (interrupted)"));
  const std::string csv = ReadFile(r.csv_path);
  CHECK_THAT(csv, Catch::Contains("a,success,3,0.5,0.3606,"));
  CHECK_THAT(csv, Catch::Contains(",0.81,InfoBot Table 2"));
  CHECK_THAT(r.markdown, Catch::Contains("| success | 0.5 ± 0.3606 ["));
  CHECK_THAT(r.markdown, Catch::Contains("*paper 0.81*"));
  CHECK_THAT(r.markdown, Catch::Contains("| runs | 3 | 1 | 1 |"));
  CHECK(StudentT95(1) == 12.706);
  CHECK(StudentT95(1000) == 1.96);
  REQUIRE_THROWS_WITH(WriteReport((root / "nothing").string()), Catch::Contains("no experiment folder"));
  fs::create_directories(root.parent_path() / "empty");
  REQUIRE_THROWS_WITH(WriteReport((root.parent_path() / "empty").string()), Catch::Contains("holds no runs"));
}

TEST_CASE("report: the pairs of \"compare\" tested per headline metric, a sweep by its best point", "[report][compare]") {
  const fs::path root = TempDir("report_compare") / "exp";
  const Json compare = Json::parse(R"([["infobot", "count"], ["infobot", "icm"], ["count", "solo"]])");
  auto run = [&](const std::string& variant, int seed, double success, const Json& extra) {
    const fs::path dir = root / variant / ("seed-" + std::to_string(seed));
    Summary(dir, "complete", {{"success", success}, {"policy_loss", 0.1}});
    Json config = {{"variant", variant}, {"compare", compare}};
    config.update(extra);
    WriteFileAtomic((dir / "config.json").string(), config.dump());
  };
  const std::vector<double> infobot = {0.2, 0.4, 0.9}, count = {0.1, 0.2, 0.3};
  for (int s = 0; s < 3; ++s) run("infobot", s, infobot[s], Json::object());
  for (int s = 0; s < 3; ++s) run("count", s, count[s], Json::object());
  const Json point = {{"sweep_point", {{"base", "icm"}, {"values", {{"agent.bonus.beta", 0.1}}}}}};
  run("icm.beta-0.1", 0, 0.0, point);
  run("icm.beta-0.1", 1, 0.1, point);
  const Json best = {{"sweep_point", {{"base", "icm"}, {"values", {{"agent.bonus.beta", 0.01}}}}}};
  run("icm.beta-0.01", 0, 0.6, best);
  run("icm.beta-0.01", 1, 0.8, best);
  run("solo", 0, 0.7, Json::object());
  const ReportResult r = WriteReport(root.string());
  REQUIRE(r.comparisons.size() == 3);  // policy_loss is not a headline metric
  const Comparison& c = r.comparisons[0];
  CHECK(c.metric == "success");
  CHECK(c.t == Approx(1.3887301));
  CHECK(c.dof == Approx(2.3058824));
  CHECK(c.p == Approx(0.283834).margin(1e-5));
  CHECK(r.comparisons[1].b_variant == "icm.beta-0.01");
  CHECK(r.comparisons[2].separate == "n < 2");
  CHECK_THAT(r.markdown, Catch::Contains("## Comparisons"));
  CHECK_THAT(r.markdown, Catch::Contains(
                             "| success | infobot: 0.5 ± 0.3606 (3) | count: 0.2 ± 0.1 (3) | 0.3 | 1.389 | 2.306 | 0.2838 | no | "
                             "0.3 [-0.3573, 0.9573] (3) | no |"));
  CHECK_THAT(r.markdown, Catch::Contains("| icm → icm.beta-0.01: 0.7 ± 0.1414 (2) |"));
  CHECK_THAT(r.markdown, Catch::Contains("| solo: 0.7 ± 0 (1) | n < 2 | n < 2 | n < 2 | n < 2 | n < 2 |"));
  CHECK_THAT(r.markdown, Catch::Contains("the comparisons: `report_compare.csv`"));
  REQUIRE(r.compare_csv_path == (root / "report_compare.csv").string());
  const std::string csv = ReadFile(r.compare_csv_path);
  CHECK_THAT(csv, Catch::Contains(
                      "\ninfobot,count,success,infobot,count,3,0.5,0.3606,3,0.2,0.1,0.3,1.389,2.306,0.2838,no,3,0.3,-0.3573,0.9573,no\n"));
  CHECK_THAT(csv, Catch::Contains("\ncount,solo,success,count,solo,3,0.2,0.1,1,0.7,0,,,,,n < 2,1,-0.6,,,n < 2\n"));  // seed 0 alone
  // A config whose "compare" is not pairs is refused by name.
  WriteFileAtomic((root / "count" / "seed-0" / "config.json").string(), R"({"compare": [["count"]]})");
  CHECK_THROWS_WITH(WriteReport(root.string()), Catch::Contains("config.json: \"compare\" holds an array, not a pair of variant names"));
  // Without "compare": no comparisons and no report_compare.csv.
  const fs::path plain = TempDir("report_plain") / "exp";
  Summary(plain / "a" / "seed-0", "complete", {{"success", 0.5}});
  const ReportResult none = WriteReport(plain.string());
  CHECK(none.comparisons.empty());
  CHECK(none.compare_csv_path.empty());
  CHECK_FALSE(fs::exists(plain / "report_compare.csv"));
  CHECK_THAT(none.markdown, !Catch::Contains("Comparisons"));
}

TEST_CASE("metrics files: a resumed run cuts them back to its checkpoint, torn lines included", "[report]") {
  const fs::path dir = TempDir("metrics");
  const std::vector<std::string> cols = {"step", "update", "return"};
  {
    MetricsWriter w(dir.string(), cols, -1);
    for (int u = 1; u <= 5; ++u) w.Write(Json{{"step", 10 * u}, {"update", u}, {"return", u == 3 ? Json() : Json(0.5 * u)}});
  }
  {  // a process killed mid-write leaves half a line
    std::ofstream f(dir / "metrics.csv", std::ios::app);
    f << "60,6";
  }
  MetricsTable t = ReadMetricsCsv((dir / "metrics.csv").string());
  REQUIRE(t.rows.size() == 5);
  CHECK(std::isnan(t.rows[2][2]));  // an empty cell
  {
    MetricsWriter w(dir.string(), cols, 3);  // resume from the checkpoint at update 3
    w.Write(Json{{"step", 40}, {"update", 4}, {"return", 9.0}});
  }
  t = ReadMetricsCsv((dir / "metrics.csv").string());
  REQUIRE(t.rows.size() == 4);
  CHECK(t.rows[3][1] == 4);
  CHECK(t.rows[3][2] == 9.0);
  const std::string jsonl = ReadFile((dir / "metrics.jsonl").string());
  CHECK(std::count(jsonl.begin(), jsonl.end(), '\n') == 4);
  CHECK_THAT(jsonl, Catch::Contains("{\"return\":9.0,\"step\":40,\"update\":4}"));
  // Another column set is refused rather than mixed in.
  REQUIRE_THROWS_WITH(MetricsWriter(dir.string(), {"step", "update"}, 3), Catch::Contains("columns differ"));
  REQUIRE_THROWS_WITH(WriteFileAtomic("/nonexistent/dir/x.json", "{}"), Catch::Contains("/nonexistent/dir/x.json"));
}

TEST_CASE("report: a damaged summary or metrics file is refused by name, never an internal error", "[report]") {
  const fs::path root = TempDir("report_bad") / "exp";
  fs::create_directories(root / "a" / "seed-0");
  const std::string summary = (root / "a" / "seed-0" / "summary.json").string();
  WriteFileAtomic(summary, R"({"status": 3, "final": {}})");
  CHECK_THROWS_WITH(WriteReport(root.string()), Catch::Contains(summary + ": \"status\" is 3, not a string"));
  WriteFileAtomic(summary, R"({"status": "complete", "final": {"return": "x"}})");
  CHECK_THROWS_WITH(WriteReport(root.string()), Catch::Contains("final \"return\" is \"x\", not a number"));
  WriteFileAtomic(summary, R"({"status": "complete", "env_steps": -4, "final": {}})");
  CHECK_THROWS_WITH(WriteReport(root.string()), Catch::Contains("\"env_steps\" is -4, not a count"));
  // A metrics cell that is not a number names the file, line and column.
  const std::string csv = (root / "a" / "seed-0" / "metrics.csv").string();
  WriteFileAtomic(csv, "step,update,return\n10,1,0.5\n20,x2,0.6\n");
  CHECK_THROWS_WITH(ReadMetricsCsv(csv), Catch::Contains(csv + ":3: the update cell \"x2\" is not a number"));
}

TEST_CASE("report efficiency: env steps to 90 % of the way to the reference's level, per variant", "[report]") {
  const fs::path root = TempDir("report_efficiency") / "exp";
  const Json eff = Json::parse(R"({"metric": "success", "reference": "infobot", "fraction": 0.9})");
  auto run = [&](const std::string& variant, int seed, const std::vector<double>& curve) {
    const fs::path dir = root / variant / ("seed-" + std::to_string(seed));
    Summary(dir, "complete", {{"success", curve.back()}});
    WriteFileAtomic((dir / "config.json").string(), Json{{"variant", variant}, {"efficiency", eff}}.dump());
    std::string csv = "step,success,return\n";
    for (size_t i = 0; i < curve.size(); ++i)
      csv += std::to_string(10 * (i + 1)) + "," + std::to_string(curve[i]) + ",\n";
    WriteFileAtomic((dir / "metrics.csv").string(), csv);
  };
  // infobot starts at 0.1 on average and ends at 1.0: the target is 0.1 + 0.9 * 0.9 = 0.91.
  run("infobot", 0, {0.0, 0.2, 0.6, 1.0});
  run("infobot", 1, {0.2, 0.4, 0.95, 1.0});
  run("count", 0, {0.0, 0.3, 0.92});
  run("count", 1, {0.0, 0.1, 0.2});  // never gets there
  const ReportResult r = WriteReport(root.string());
  CHECK_THAT(r.markdown, Catch::Contains("## Sample efficiency"));
  CHECK_THAT(r.markdown, Catch::Contains("first reaches 0.91, 90 % of the way from infobot's start (0.1"));
  CHECK_THAT(r.markdown, Catch::Contains("| infobot | 2 / 2 | 35 ± 7 |"));
  CHECK_THAT(r.markdown, Catch::Contains("| count | 1 / 2 | 30 |"));
  CHECK(ReadFile((root / "report_efficiency.csv").string()) ==
        "variant,runs,reached,steps_mean,steps_std\ncount,2,1,30,\ninfobot,2,2,35,7\n");
  // A falling metric (a cost): the target lies below the start.
  const Curve falling{"seed-0", {10, 20, 30}, {5, 2, 1}};
  CHECK(StepsToReach(falling, 1.5, false) == 30);
  CHECK(std::isnan(StepsToReach(falling, 0.5, false)));
  // A reference without runs: the section says why, and no CSV is written.
  const fs::path lone = TempDir("report_efficiency_lone") / "exp";
  Summary(lone / "a" / "seed-0", "complete", {{"success", 0.5}});
  WriteFileAtomic((lone / "a" / "seed-0" / "config.json").string(),
                  Json{{"variant", "a"}, {"efficiency", {{"metric", "success"}, {"reference", "b"}, {"fraction", 0.9}}}}.dump());
  const ReportResult l = WriteReport(lone.string());
  CHECK_THAT(l.markdown, Catch::Contains("No table: the reference variant \"b\" has no complete run that logged success."));
  CHECK_FALSE(fs::exists(lone / "report_efficiency.csv"));
}

TEST_CASE("report headline: the declared metrics lead the table in their order, then evaluation, then the rest",
          "[report]") {
  const fs::path root = TempDir("report_headline") / "exp";
  Summary(root / "a" / "seed-0", "complete", {{"success", 0.5}, {"kl", 0.1}, {"eval/train/success", 0.4}, {"zeta", 1.0}});
  WriteFileAtomic((root / "a" / "seed-0" / "config.json").string(),
                  Json{{"variant", "a"}, {"headline", {"zeta", "success"}}}.dump());
  const std::string md = WriteReport(root.string()).markdown;
  const size_t zeta = md.find("| zeta |"), success = md.find("| success |"), eval = md.find("| eval/train/success |"),
               kl = md.find("| kl |");
  REQUIRE((zeta != std::string::npos && success != std::string::npos && eval != std::string::npos && kl != std::string::npos));
  CHECK(zeta < success);
  CHECK(success < eval);
  CHECK(eval < kl);
}
