// tests/scenarios/experiment_test.cpp — the experiment loader: a valid file resolves completely, the
// resolved config is itself valid, and a table of bad files each give their exact message.
#include "scenarios/runner/experiment.h"

#include <catch2/catch.hpp>

using namespace infobot;
using namespace infobot::runner;

namespace {
const char* kGood = R"({
  "name": "tmaze_random",
  "scenario": {"name": "gridworld/tmaze", "params": {"corridor_length": 5}},
  "agent": {"algorithm": "random"},
  "budget": {"env_steps": 1000, "num_envs": 8},
  "seeds": [0, 4]
})";

std::string ErrorOf(const std::string& text) {
  try {
    LoadExperimentText(text, "exp.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "no error";
}
}  // namespace

TEST_CASE("a valid experiment resolves every default, and the resolved config is valid", "[experiment]") {
  const Experiment e = LoadExperimentText(kGood, "exp.json");
  CHECK(e.name == "tmaze_random");
  CHECK(e.num_envs == 8);
  CHECK(e.env_steps == 1000);
  CHECK(e.seeds == std::vector<uint64_t>{0, 4});
  CHECK(e.resolved["scenario"]["params"]["corridor_length"] == 5);
  CHECK(e.resolved["scenario"]["params"]["arm_length"] == 2);  // a default, filled in
  const Experiment again = LoadExperiment(e.resolved);
  CHECK(again.resolved == e.resolved);
  CHECK(LoadExperimentText(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seeds": 3})", "e").seeds ==
        std::vector<uint64_t>{0, 1, 2});
}

TEST_CASE("bad experiment files: one clear message each", "[experiment]") {
  const std::vector<std::pair<std::string, std::string>> table = {
      // 1. malformed JSON, with line and column
      {"{\n  \"name\": \"x\",\n  \"scenario\": {\"name\": \"gridworld/tmaze\",}\n}",
       "exp.json: invalid JSON at line 3, column 42: syntax error while parsing object key"},
      // 2. empty file
      {"  \n", "exp.json: the file is empty; expected a JSON object"},
      // 3. the document is not an object
      {"[1, 2]", "(document root): expected a JSON object, got an array"},
      // 4. missing required key
      {R"({"scenario": {"name": "gridworld/tmaze"}})", "/name: missing required key \"name\""},
      // 5. unknown top-level key, with a suggestion
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seed": [1]})",
       "/seed: unknown key; did you mean \"seeds\"?"},
      // 6. wrong type for the name
      {R"({"name": 3, "scenario": {"name": "gridworld/tmaze"}})", "/name: expected a string, got 3"},
      // 7. a name that cannot be a folder
      {R"({"name": "a/b", "scenario": {"name": "gridworld/tmaze"}})", "/name: \"a/b\" is used as a folder name"},
      // 8. unknown scenario, with a suggestion
      {R"({"name": "x", "scenario": {"name": "gridworld/tmase"}})",
       "/scenario/name: unknown scenario \"gridworld/tmase\"; did you mean \"gridworld/tmaze\"?"},
      // 9. unknown parameter, with a suggestion
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"corridor_lenght": 3}}})",
       "/scenario/params/corridor_lenght: unknown key; did you mean \"corridor_length\"?"},
      // 10. parameter of the wrong type
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"arm_length": "three"}}})",
       "/scenario/params/arm_length: expected an integer in [1, 64], got \"three\""},
      // 11. parameter out of range
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"corridor_length": 0}}})",
       "/scenario/params/corridor_length: expected an integer in [1, 64], got 0"},
      // 12. a choice outside its values
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"goal_side": "up"}}})",
       "/scenario/params/goal_side: expected one of \"random\", \"left\" or \"right\", got \"up\""},
      // 13. a rule across parameters
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"max_steps": 3}}})",
       "/scenario/params/max_steps: must be at least corridor_length + arm_length = 6"},
      // 14. a non-integer where an integer is needed
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "budget": {"num_envs": 2.5}})",
       "/budget/num_envs: expected an integer in [1, 4096], got 2.5"},
      // 15. a budget smaller than one step per instance
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "budget": {"env_steps": 4, "num_envs": 8}})",
       "/budget/env_steps: must be at least num_envs (8)"},
      // 16. an unknown algorithm, with the allowed values
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"algorithm": "randon"}})",
       "/agent/algorithm: expected one of \"random\", got \"randon\"; did you mean \"random\"?"},
      // 17. duplicate seeds
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seeds": [1, 2, 1]})",
       "/seeds/2: seed 1 is listed twice"},
      // 18. seeds of the wrong type
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seeds": "0-3"})",
       "/seeds: expected a list of seeds ([0, 1, 2]) or a seed count (3), got \"0-3\""},
      // 19. an empty seed list
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seeds": []})",
       "/seeds: expected at least one seed, got an empty array"},
      // 20. a negative seed
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seeds": [-1]})",
       "/seeds/0: expected an integer in [0, 9007199254740992], got -1"},
      // 21. the scenario given as a string instead of an object
      {R"({"name": "x", "scenario": "gridworld/tmaze"})", "/scenario: expected a JSON object, got \"gridworld/tmaze\""},
      // 22. a boolean parameter given as a number... (tmaze has none: a float given a string)
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze", "params": {"step_cost": "0.1"}}})",
       "/scenario/params/step_cost: expected a number in [0, 10], got \"0.1\""},
  };
  REQUIRE(table.size() >= 15);
  for (size_t i = 0; i < table.size(); ++i) {
    INFO("case " << i + 1 << ": " << table[i].first);
    CHECK_THAT(ErrorOf(table[i].first), Catch::StartsWith(table[i].second));
  }
}

TEST_CASE("a missing file is a config error naming it", "[experiment]") {
  CHECK_THROWS_WITH(LoadExperimentFile("/nonexistent/exp.json"),
                    "/nonexistent/exp.json: cannot open the file (does it exist and is it readable?)");
}

TEST_CASE("errors from a file carry the file name before the path", "[experiment]") {
  const std::string file = "experiment_test_tmp.json";
  {
    std::FILE* f = std::fopen(file.c_str(), "w");
    REQUIRE(f);
    std::fputs(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "budget": {"num_envs": 0}})", f);
    std::fclose(f);
  }
  CHECK_THROWS_WITH(LoadExperimentFile(file),
                    "experiment_test_tmp.json:/budget/num_envs: expected an integer in [1, 4096], got 0");
  std::remove(file.c_str());
}
