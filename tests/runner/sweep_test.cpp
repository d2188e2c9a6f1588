// tests/runner/sweep_test.cpp — sweeps: points crossed with the variants and named by their values,
// each resolved config valid and sweep-free, the plan's round trip, --variant on bases and points,
// and a table of bad sweeps with their messages.
#include "runner/sweep.h"

#include <catch2/catch.hpp>

#include "runner/experiment.h"
#include "tests/runner/plan_util.h"

using namespace infobot;
using namespace infobot::runner;

namespace {

// A top-level sweep of two keys (one written as a JSON pointer), a variant that drops it, one that
// adds a key and drops another, and one that drops every key.
const char* kSweep = R"({
  "name": "sw",
  "scenario": {"name": "gridworld/tmaze"},
  "agent": {"network": {"z_dim": 8}},
  "budget": {"env_steps": 2000, "num_envs": 4},
  "seeds": 2,
  "sweep": {"agent.options.beta": [0.1, 0.01, 0.005], "/agent/options/lr": [7e-4, 3e-4]},
  "compare": [["icm", "baseline"], ["wide", "icm.beta-0.1.lr-0.0007"]],
  "variants": {
    "icm": {},
    "baseline": {"agent": {"network": {"bottleneck": "none"}}, "sweep": null},
    "wide": {"sweep": {"agent.network.z_dim": [4, 32], "/agent/options/lr": null}},
    "plain": {"sweep": {"agent.options.beta": null, "/agent/options/lr": null}}
  }
})";

using testing::PlanError;

std::vector<std::string> Names(const Plan& plan) {
  std::vector<std::string> names;
  for (const auto& e : plan.variants) names.push_back(e.variant);
  return names;
}

}  // namespace

TEST_CASE("sweep: each point is its own variant, named by its values, resolved without the sweep",
          "[sweep][experiment]") {
  const Plan plan = LoadPlan(ParseJson(kSweep, "p.json"));
  CHECK(Names(plan) == std::vector<std::string>{"baseline", "icm.beta-0.005.lr-0.0003", "icm.beta-0.005.lr-0.0007",
                                                "icm.beta-0.01.lr-0.0003", "icm.beta-0.01.lr-0.0007",
                                                "icm.beta-0.1.lr-0.0003", "icm.beta-0.1.lr-0.0007", "plain",
                                                "wide.z_dim-32.beta-0.005", "wide.z_dim-32.beta-0.01",
                                                "wide.z_dim-32.beta-0.1", "wide.z_dim-4.beta-0.005",
                                                "wide.z_dim-4.beta-0.01", "wide.z_dim-4.beta-0.1"});
  auto find = [&](const std::string& v) -> const Experiment& {
    for (const auto& e : plan.variants)
      if (e.variant == v) return e;
    FAIL("no variant " << v);
    return plan.variants[0];
  };
  const Experiment& p = find("icm.beta-0.01.lr-0.0003");
  CHECK(p.agent.options.Float("beta") == 0.01);
  CHECK(p.agent.options.Float("lr") == 3e-4);
  CHECK(p.agent.network.z_dim == 8);
  CHECK(p.sweep_base == "icm");
  CHECK(p.resolved["sweep_point"] ==
        Json::parse(R"({"base": "icm", "values": {"agent.options.beta": 0.01, "/agent/options/lr": 0.0003}})"));
  const Experiment& w = find("wide.z_dim-32.beta-0.005");
  CHECK(w.agent.network.z_dim == 32);
  CHECK(w.agent.options.Float("lr") == 7e-4);  // the lr key dropped: a2c's default
  CHECK(find("baseline").agent.network.bottleneck == "none");
  CHECK(find("baseline").sweep_base.empty());
  CHECK_FALSE(find("plain").resolved.contains("sweep_point"));  // every key dropped: no sweep
  for (const auto& e : plan.variants) {
    INFO(e.variant);
    CHECK_FALSE(e.resolved.contains("sweep"));
    CHECK(e.compare.size() == 2);
    // Each run's resolved config is itself a valid input (its compare names are not checked: it
    // is one variant of the experiment) and resolves to itself.
    const Json run = e.RunConfig(1);
    const Experiment again = LoadExperiment(run);
    CHECK(again.resolved == run);
    CHECK(LoadPlan(run).variants[0].resolved == run);
  }
  // The plan written out (infobot validate) loads back to the same variants in the same order,
  // the swept variant's name still a valid "compare" name, and holds no sweep.
  const Json written = PlanToJson(plan);
  CHECK_FALSE(written.contains("sweep"));
  for (auto it = written["variants"].begin(); it != written["variants"].end(); ++it)
    CHECK_FALSE(it.value().contains("sweep"));
  const Plan back = LoadPlan(ParseJson(written.dump(2), "validate output"));
  REQUIRE(back.variants.size() == plan.variants.size());
  for (size_t i = 0; i < plan.variants.size(); ++i) {
    CHECK(back.variants[i].variant == plan.variants[i].variant);
    CHECK(back.variants[i].resolved == plan.variants[i].resolved);
  }
  // ...and a written point's base still selects its points.
  PlanOptions icm;
  icm.variants = {"icm"};
  CHECK(LoadPlan(written, icm).variants.size() == 6);
}

TEST_CASE("sweep: --variant takes a swept variant (all its points) or one point", "[sweep][experiment]") {
  PlanOptions o;
  o.variants = {"icm"};
  CHECK(LoadPlan(ParseJson(kSweep, "p.json"), o).variants.size() == 6);
  o.variants = {"icm.beta-0.01.lr-0.0003", "baseline"};
  CHECK(Names(LoadPlan(ParseJson(kSweep, "p.json"), o)) ==
        std::vector<std::string>{"baseline", "icm.beta-0.01.lr-0.0003"});
  o.variants = {"icn"};
  const std::string err = PlanError(kSweep, o);
  CHECK_THAT(err, Catch::StartsWith("--variant: no variant \"icn\"; did you mean \"icm\"? (variants: \"baseline\", "
                                    "\"icm.beta-0.005.lr-0.0003\""));
  CHECK_THAT(err, Catch::EndsWith("; swept variants, each selecting all its points: \"icm\", \"wide\")"));
  // A sweep without variants: the points of "default"; --set reaches the sweep too.
  PlanOptions set;
  set.set = {"/sweep/agent.options.lr=[0.001, 0.002]"};
  const Plan one = LoadPlan(ParseJson(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}})", "x.json"), set);
  CHECK(Names(one) == std::vector<std::string>{"default.lr-0.001", "default.lr-0.002"});
  CHECK(one.variants[1].agent.options.Float("lr") == 0.002);
}

TEST_CASE("sweep values in names: the shortest exact number, booleans, plain strings", "[sweep]") {
  CHECK(SweepValueName(Json(0.0003)) == "0.0003");
  CHECK(SweepValueName(Json(7e-4)) == "0.0007");
  CHECK(SweepValueName(Json(1e-5)) == "1e-5");
  CHECK(SweepValueName(Json(2.5e-7)) == "2.5e-7");
  CHECK(SweepValueName(Json(1e20)) == "1e20");
  CHECK(SweepValueName(Json(10.0)) == "10");  // whole numbers in digits, not 1e1
  CHECK(SweepValueName(Json(1000.0)) == "1000");
  CHECK(SweepValueName(Json(-20.0)) == "-20");
  CHECK(SweepValueName(Json(0.1)) == "0.1");
  CHECK(SweepValueName(Json(1.0)) == "1");
  CHECK(SweepValueName(Json(-0.5)) == "-0.5");
  CHECK(SweepValueName(Json(0.1 + 0.2)) == "0.30000000000000004");  // exact, not rounded to a clash
  CHECK(SweepValueName(Json(100)) == "100");
  CHECK(SweepValueName(Json(-3)) == "-3");
  CHECK(SweepValueName(Json(true)) == "true");
  CHECK(SweepValueName(Json("count")) == "count");
  CHECK(SweepValueName(Json("high_value")) == "high_value");
  CHECK(SweepValueName(Json("two words")).empty());
  CHECK(SweepValueName(Json("")).empty());
  CHECK(SweepValueName(Json()).empty());
  CHECK(SweepValueName(Json::array({1})).empty());
}

TEST_CASE("bad sweeps: one clear message each", "[sweep][experiment]") {
  const std::string head = R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, )";
  const std::vector<std::pair<std::string, std::string>> table = {
      {R"("sweep": [1])",
       "/sweep: expected an object of paths and value lists ({\"agent.options.lr\": [0.001, 0.0003]}), got an array"},
      {R"("sweep": null)",
       "/sweep: expected an object of paths and value lists ({\"agent.options.lr\": [0.001, 0.0003]}), got null (null "
       "drops a sweep only in a variant's patch)"},
      {R"("variants": {"a": {"sweep": 3}})", "/variants/a/sweep: expected an object of paths and value lists"},
      {R"("sweep": {"agent.options.lr": []})",
       "/sweep/agent.options.lr: expected a non-empty list of values to sweep ([0.001, 0.0003]), got an empty array"},
      {R"("sweep": {"agent.options.lr": 0.001})",
       "/sweep/agent.options.lr: expected a non-empty list of values to sweep ([0.001, 0.0003]), got 0.001"},
      {R"("variants": {"a": {"sweep": {"agent.options.lr": []}}})",
       "/variants/a/sweep/agent.options.lr: expected a non-empty list"},
      {R"("sweep": {"agent.network.actor_hidden": [[64], [128]]})",
       "/sweep/agent.network.actor_hidden/0: a swept value names its point, so it must be a number, a boolean or a "
       "string of letters, digits, '_', '-' and '.'; got an array"},
      {R"("sweep": {"description": ["two words"]})", "/sweep/description/0: a swept value names its point"},
      {R"("sweep": {"agent.options.lr": [0.001, 1e-3]})",
       "/sweep/agent.options.lr/1: 0.001 gives the same point name (\"lr-0.001\") as 0.001 at "
       "/sweep/agent.options.lr/0"},
      {R"("sweep": {"agent.network.z_dim": [8, 8.0]})",
       "/sweep/agent.network.z_dim/1: 8.0 gives the same point name (\"z_dim-8\")"},
      {R"("seeds": 2, "sweep": {"seeds.x": [1]})", "/sweep/seeds.x: 'seeds' is 2, not an object"},
      {R"("sweep": {"agent..lr": [1]})", "/sweep/agent..lr: has an empty key"},
      {R"("sweep": {"": [1]})", "/sweep/: has an empty key"},
      {R"("sweep": {"/agent/options/lr~2": [1]})", "/sweep/~1agent~1options~1lr~02: '~' must be followed by 0"},
      {R"("sweep": {"variant": ["a"]})", "/sweep/variant: \"variant\" cannot be swept"},
      {R"("sweep": {"agent.options.lr": [0.001], "/agent/options/lr": [0.002]})",
       "/sweep/agent.options.lr: names the same value as /sweep/~1agent~1options~1lr; sweep it once"},
      {R"("sweep": {"/scenario/params/a b": [1]})",
       "/sweep/~1scenario~1params~1a b: the last key \"a b\" names the points"},
      {R"("sweep": {"a.b1": [0, 1, 2, 3, 4, 5], "a.b2": [0, 1, 2, 3, 4, 5], "a.b3": [0, 1, 2, 3, 4, 5], "a.b4": [0, 1, 2, 3, 4, 5]})",
       "/sweep/a.b4: the sweep makes more than 1000 points for one variant"},
      {R"("sweep": {"agent.options.lr": [0.001]}, "sweep_point": {"base": "a", "values": {"x": 1}})",
       "/sweep_point: sweep_point is written by the sweep into each of its points; remove it (or the sweep)"},
      // A key the sweep creates is refused by the validator at its path, naming the sweep key.
      {R"("sweep": {"agent.options.betta": [0.1]})", "/agent/options/betta: unknown key; did you mean \"beta\"?"},
      {R"("sweep": {"agent.options.lr": [0.001, 5]})",
       "/agent/options/lr: expected a number in [1e-08, 1], got 5 (in the sweep point \"default.lr-5\", the value set "
       "by /sweep/agent.options.lr)"},
      // An error in a variant's own keys: at its path, naming the point.
      {R"("sweep": {"agent.options.lr": [0.001]}, "variants": {"a": {}, "b": {"agent": {"network": {"bodyy": "mlp"}}}})",
       "/variants/b/agent/network/bodyy: unknown key; did you mean \"body\"?"},
      // Points must have names of their own.
      {R"("variants": {"a": {"sweep": {"agent.options.lr": [0.001]}}, "a.lr-0.001": {}})",
       "/variants/a/sweep/agent.options.lr: \"a.lr-0.001\" names two variants, a point of \"a\" and the variant "
       "\"a.lr-0.001\"; rename a variant or change the values"},
      {R"("variants": {"a": {"sweep": {"agent.options.lr": [0.001]}}, "a.lr-0.001": {"sweep": {"agent.options.beta": [0.1]}}})",
       "/variants/a/sweep/agent.options.lr: \"a.lr-0.001\" is a point of \"a\" and also names the points of "
       "\"a.lr-0.001\" (for --variant and \"compare\"); rename one of them"},
  };
  for (size_t i = 0; i < table.size(); ++i) {
    INFO("case " << i + 1 << ": " << table[i].first);
    CHECK_THAT(PlanError(head + table[i].first + "}"), Catch::StartsWith(table[i].second));
  }
  CHECK_THAT(
      PlanError(head + R"("sweep": {"agent.options.betta": [0.1]}})"),
      Catch::EndsWith("(in the sweep point \"default.betta-0.1\", the value set by /sweep/agent.options.betta)"));
  CHECK_THAT(PlanError(head + table[21].first + "}"), Catch::EndsWith("(in the sweep point \"b.lr-0.001\")"));
}
