// tests/runner/experiment_test.cpp — the experiment loader: a valid file resolves completely, the
// resolved config is itself valid, and a table of bad files each give their exact message.
#include "runner/experiment.h"
#include "tests/runner/plan_util.h"

#include <catch2/catch.hpp>

#include "agents/algorithm.h"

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
  // agent.fast: on by default and recorded (the two paths give different trajectories).
  const Experiment a2c = LoadExperimentText(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}})", "e");
  CHECK(a2c.agent.fast);
  CHECK(a2c.resolved["agent"]["fast"] == true);
  CHECK_FALSE(LoadExperimentText(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"fast": false}})", "e")
                  .agent.fast);
  const Experiment again = LoadExperiment(e.resolved);
  CHECK(again.resolved == e.resolved);
  CHECK(LoadExperimentText(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "seeds": 3})", "e").seeds ==
        std::vector<uint64_t>{0, 1, 2});
}

// A table on purpose (over 100 lines of data): one bad file and its exact message per row.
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
       "/agent/algorithm: expected one of \"a2c\", \"ppo\", \"random\", \"reinforce\" or \"sac\", got \"randon\"; did you mean \"random\"?"},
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
      // 23. a network key misspelt
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"network": {"z_dims": 8}}})",
       "/agent/network/z_dims: unknown key; did you mean \"z_dim\"?"},
      // 24. another algorithm's option
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"algorithm": "a2c", "options": {"epochs": 4}}})",
       "/agent/options/epochs: unknown key"},
      // 25. a random agent given a network (it would be silently unused)
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"algorithm": "random", "network": {}}})",
       "/agent/network: unknown key"},
      // 26. the infobot bonus without its checkpoint
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"bonus": {"type": "infobot"}}})",
       "/agent/bonus/checkpoint: the infobot bonus needs the training checkpoint"},
      // 27. an evaluation scenario with a bad parameter (merged onto the training scenario's)
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "evaluation": {"scenarios": {"long": {"params": {"corridor_length": 99}}}}})",
       "/evaluation/scenarios/long/params/corridor_length: expected an integer in [1, 64], got 99"},
      // 28. a reference without its source
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "reference": {"metric": "return", "value": 1}})",
       "/reference/source: missing required key \"source\""},
      // 29. a learning rate out of range
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"options": {"lr": 5}}})",
       "/agent/options/lr: expected a number in [1e-08, 1], got 5"},
      // 30. the listener gate on a scenario without messages
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"comm": {"mode": "gate"}}})",
       "/agent/comm/mode: the gate withholds messages received on the goal channel, and gridworld/tmaze's goal channel holds none"},
      // 31a. positive signalling with another trainer
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"algorithm": "ppo", "comm": {"signal_coef": 0.1}}})",
       "/agent/comm/signal_coef: positive signalling is implemented for a2c only (algorithm is \"ppo\")"},
      // 31b. the differentiable channel with another trainer, or without messages delivered
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"algorithm": "ppo", "comm": {"differentiable": true}}})",
       "/agent/comm/differentiable: the differentiable channel is implemented for a2c only (algorithm is \"ppo\")"},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"mode": "off", "differentiable": true}}})",
       "/agent/comm/differentiable: needs \"mode\": \"on\" (messages delivered), got \"off\""},
      // 31. a gate threshold without the gate
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"tau": 0.1}}})",
       "/agent/comm/tau: tau is the gate's threshold; it needs \"mode\": \"gate\""},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"gate_warmup": 0.1}}})",
       "/agent/comm/gate_warmup: gate_warmup schedules the gate; it needs \"mode\": \"gate\""},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"mode": "gate", "tau_warmup": 2}}})",
       "/agent/comm/tau_warmup: "},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"options": {"beta_warmup": 1.5}}})",
       "/agent/options/beta_warmup: "},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"mode": "off", "habit": "learned"}}})",
       "/agent/comm/habit: a habit is what a listener does without its messages; \"mode\" is \"off\""},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"algorithm": "ppo", "comm": {"habit": "learned"}}})",
       "/agent/comm/habit: the learned habit is implemented for a2c only (algorithm is \"ppo\")"},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"kl_cost": "actions"}}})",
       "/agent/comm/kl_cost: "},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"algorithm": "ppo", "comm": {"kl_cost": "action"}}})",
       "/agent/comm/kl_cost: the action-level KL cost is implemented for a2c only (algorithm is \"ppo\")"},
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"comm": {"mode": "off", "kl_cost": "action"}}})",
       "/agent/comm/kl_cost: \"action\" prices the messages a listener hears; \"mode\" is \"off\""},
      // 31c. the raw-kernel switch is a boolean
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"fast": "yes"}})", "/agent/fast: "},
      // 32. the gate with another trainer
      {R"({"name": "x", "scenario": {"name": "particles/reference"}, "agent": {"algorithm": "ppo", "comm": {"mode": "gate"}}})",
       "/agent/comm/mode: the listener gate is implemented for \"a2c\" only"},
      // an algorithm's option misspelt: its own table suggests the name
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"algorithm": "ppo", "options": {"n_step": 64}}})",
       "/agent/options/n_step: unknown key; did you mean \"n_steps\"?"},
      // a value outside the algorithm's table's range
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"options": {"rms_alpha": 2}}})",
       "/agent/options/rms_alpha: expected a number in [0, 1], got 2"},
      // the random agent has no options
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"algorithm": "random", "options": {}}})",
       "/agent/options: unknown key"},
      // sac on a discrete action space, or with another body
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"algorithm": "sac"}})",
       "/agent/algorithm: sac needs a continuous action space with finite bounds and no discrete part; gridworld/tmaze's actions are"},
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"algorithm": "sac", "network": {"body": "gru"}}})",
       "/agent/network/body: \"gru\" is not implemented for sac (it has \"mlp\")"},
      // sac's actor without hidden layers; convolutions without the cnn body; a kernel too big
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"algorithm": "sac", "network": {"actor_hidden": []}}})",
       "/agent/network/actor_hidden: sac's actor needs at least one hidden layer"},
      {R"({"name": "x", "scenario": {"name": "atari/breakout"}, "agent": {"network": {"conv": [{"channels": 8}]}}})",
       "/agent/network/conv: the convolutions are the cnn body's; this network's body is \"mlp\""},
      {R"({"name": "x", "scenario": {"name": "atari/breakout"}, "agent": {"network": {"body": "cnn", "conv": [{"channels": 8, "kernel": 2, "stride": 0}]}}})",
       "/agent/network/conv/0/stride: expected an integer in [1, 16], got 0"},
      // a sac option misspelt, and out of range
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"algorithm": "sac", "options": {"batchsize": 64}}})",
       "/agent/options/batchsize: unknown key; did you mean \"batch_size\"?"},
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"algorithm": "sac", "options": {"tau": 2}}})",
       "/agent/options/tau: expected a number in [0, 1], got 2"},
      // a bonus where it is not implemented, or where it would read normalised observations
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"algorithm": "sac", "bonus": {"type": "count"}}})",
       "/agent/bonus/type: exploration bonuses are not implemented for sac"},
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"algorithm": "ppo", "options": {"normalize_obs": true}, "bonus": {"type": "count"}}})",
       "/agent/bonus/type: the bonus reads the raw observations and ppo's normalize_obs feeds the normalised ones"},
      // the value-buffer goal: its keys, and a scenario that has its own goal
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"goal": {"type": "best"}}})",
       "/agent/goal/type: expected one of \"none\", \"high_value\" or \"low_value\", got \"best\""},
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"goal": {"type": "high_value", "buffer": 0}}})",
       "/agent/goal/buffer: expected an integer in [1, 10000000], got 0"},
      {R"({"name": "x", "scenario": {"name": "control/hopper"}, "agent": {"goal": {"type": "high_value", "refresh_every": 5}}})",
       "/agent/goal/refresh_every: unknown key (allowed: \"type\", \"buffer\", \"refresh\")"},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": {"goal": {"type": "high_value"}}})",
       "/agent/goal/type: gridworld/tmaze has its own goal channel (2 values); the value-buffer goal is for scenarios without one"},
      // a sweep in a single run's config (LoadPlan expands it into variants)
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "sweep": {}})",
       "/sweep: sweeps are expanded into variants by `infobot run` (LoadPlan); a single run's config has none"},
      // compare: a list of pairs of two distinct folder names, each pair once
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "compare": {"a": "b"}})",
       "/compare: expected a list of variant pairs ([[\"infobot\", \"baseline\"]]), got an object"},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "compare": [["a"]]})",
       "/compare/0: expected a pair of variant names ([\"infobot\", \"baseline\"]), got an array"},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "compare": [["a", "b/c"]]})",
       "/compare/0/1: \"b/c\" is used as a folder name"},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "compare": [["a", "a"]]})",
       "/compare/0: compares \"a\" with itself; name two different variants"},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "compare": [["a", "b"], ["b", "a"]]})",
       "/compare/1: compares the same two variants as /compare/0"},
      // sweep_point: what the sweep writes into each of its points
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "sweep_point": {"base": "a"}})",
       "/sweep_point/values: missing required key \"values\""},
      {R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "sweep_point": {"base": "a", "values": {}}})",
       "/sweep_point/values: expected the point's values by sweep key"},
  };
  REQUIRE(table.size() >= 15);
  for (size_t i = 0; i < table.size(); ++i) {
    INFO("case " << i + 1 << ": " << table[i].first);
    CHECK_THAT(ErrorOf(table[i].first), Catch::StartsWith(table[i].second));
  }
}

TEST_CASE("agent.options resolve against the algorithm's own table, with its defaults", "[experiment][algorithm]") {
  auto agent = [](const std::string& block) {
    return LoadExperiment(Json::parse(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "agent": )" + block + "}"))
        .agent;
  };
  const auto a2c = agent(R"({"options": {"lr": 0.002}})");
  CHECK(a2c.algorithm == "a2c");
  CHECK(a2c.options.Float("lr") == 0.002);
  CHECK(a2c.options.Int("n_steps") == 5);
  CHECK(a2c.options.Float("rms_eps") == 1e-5);
  const auto ppo = agent(R"({"algorithm": "ppo"})");
  CHECK(ppo.options.Float("lr") == 3e-4);
  CHECK(ppo.options.Float("entropy_coef") == 0.0);
  CHECK(ppo.options.Int("n_steps") == 2048);
  CHECK(ppo.options.Float("gae_lambda") == 0.95);
  const auto reinforce = agent(R"({"algorithm": "reinforce"})");
  CHECK(reinforce.options.Float("lr") == 1e-3);
  CHECK(reinforce.options.Bool("value_baseline"));
  const auto random = agent(R"({"algorithm": "random"})");
  CHECK(random.options.ToJson() == Json::object());
  CHECK(random.ToJson() == Json{{"algorithm", "random"}});
  // The resolved block holds only the chosen algorithm's options.
  CHECK(ppo.ToJson()["options"].contains("clip"));
  CHECK_FALSE(ppo.ToJson()["options"].contains("rms_alpha"));
  // Every registered algorithm's table and capabilities.
  const auto names = agents::AlgorithmRegistry::Get().Names();
  CHECK(names == std::vector<std::string>{"a2c", "ppo", "random", "reinforce", "sac"});
  CHECK(agents::AlgorithmRegistry::Get().Find("a2c")->comm_aids);
  CHECK_FALSE(agents::AlgorithmRegistry::Get().Find("ppo")->central_critic);
  CHECK_FALSE(agents::AlgorithmRegistry::Get().Find("random")->learns);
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

// ---- plans: variants, merge patches, --set ----

namespace {
const char* kPlan = R"({
  "name": "cmp",
  "scenario": {"name": "gridworld/tmaze", "params": {"corridor_length": 3}},
  "agent": {"algorithm": "a2c", "network": {"z_dim": 8}, "options": {"beta": 0.05}},
  "budget": {"env_steps": 2000, "num_envs": 4},
  "seeds": 2,
  "variants": {
    "infobot": {},
    "baseline": {"agent": {"network": {"bottleneck": "none"}}},
    "zero_kl": {"agent": {"options": {"beta": 0}}, "reference": {"metric": "return", "value": 0.5, "source": "paper"}},
    "no_z": {"agent": {"network": {"z_dim": null}}}
  }
})";

using testing::PlanError;
}  // namespace

TEST_CASE("variants are JSON merge patches onto the base", "[experiment]") {
  const Plan plan = LoadPlan(ParseJson(kPlan, "p.json"));
  REQUIRE(plan.variants.size() == 4);
  auto find = [&](const std::string& v) -> const Experiment& {
    for (const auto& e : plan.variants)
      if (e.variant == v) return e;
    FAIL("no variant " << v);
    return plan.variants[0];
  };
  CHECK(find("infobot").agent.network.bottleneck == "kl");
  CHECK(find("infobot").agent.network.z_dim == 8);           // the base's value
  CHECK(find("baseline").agent.network.bottleneck == "none");  // objects merge...
  CHECK(find("baseline").agent.network.z_dim == 8);            // ...keeping the base's other keys
  CHECK(find("baseline").agent.options.Float("beta") == 0.05);
  CHECK(find("zero_kl").agent.options.Float("beta") == 0.0);
  CHECK(find("no_z").agent.network.z_dim == 16);  // null deletes the base's key: the default returns
  REQUIRE(find("zero_kl").references.size() == 1);
  CHECK(find("infobot").references.empty());
  for (const auto& e : plan.variants) {
    CHECK(e.seeds == std::vector<uint64_t>{0, 1});
    CHECK(e.scenario->params().Int("corridor_length") == 3);
    // Each run's resolved config is itself a valid input and resolves to itself.
    const Json run = e.RunConfig(1);
    const Experiment again = LoadExperiment(run);
    CHECK(again.resolved == run);
    CHECK(again.variant == e.variant);
    CHECK(again.seeds == std::vector<uint64_t>{1});
  }
  // Arrays replace (merge patch does not merge arrays).
  const Plan arr = LoadPlan(ParseJson(R"({"name": "a", "scenario": {"name": "gridworld/tmaze"},
      "agent": {"network": {"actor_hidden": [64, 64]}},
      "variants": {"wide": {"agent": {"network": {"actor_hidden": [256]}}}}})", "a.json"));
  CHECK(arr.variants[0].agent.network.actor_hidden == std::vector<int>{256});
}

TEST_CASE("plans: --set overrides, the variant filter and the seed count", "[experiment]") {
  PlanOptions o;
  o.set = {"agent.options.lr=0.002", "/budget/num_envs=2", "scenario.params.goal_side=left", "description=quick"};
  o.variants = {"baseline"};
  o.seeds = 3;
  const Plan plan = LoadPlan(ParseJson(kPlan, "p.json"), o);
  REQUIRE(plan.variants.size() == 1);
  const Experiment& e = plan.variants[0];
  CHECK(e.variant == "baseline");
  CHECK(e.agent.options.Float("lr") == 0.002);
  CHECK(e.num_envs == 2);
  CHECK(e.scenario->params().Str("goal_side") == "left");  // a bare word is a string
  CHECK(e.description == "quick");
  CHECK(e.seeds == std::vector<uint64_t>{0, 1, 2});
  // --set reaches into variants too, and a value that does not fit is reported where it lands.
  PlanOptions v;
  v.set = {"variants.baseline.agent.network.z_dim=0"};
  CHECK_THAT(PlanError(kPlan, v), Catch::StartsWith("/variants/baseline/agent/network/z_dim: expected an integer in [1, 1024], got 0"));
  // A JSON pointer's ~1 and ~0 are decoded (RFC 6901): the key set is "max/steps", reported escaped.
  PlanOptions tilde;
  tilde.set = {"/scenario/params/max~1steps=5"};
  CHECK_THAT(PlanError(kPlan, tilde), Catch::StartsWith("/scenario/params/max~1steps: unknown"));
  tilde.set = {"/scenario/params/a~2=5"};
  CHECK_THAT(PlanError(kPlan, tilde), Catch::Contains("'~' must be followed by 0"));
  PlanOptions bad;
  bad.set = {"seeds.x=1"};
  CHECK_THAT(PlanError(kPlan, bad), Catch::StartsWith("--set seeds.x: 'seeds' is 2, not an object"));
  bad.set = {"lr"};
  CHECK_THAT(PlanError(kPlan, bad), Catch::StartsWith("--set: expected path=value"));
  PlanOptions unknown;
  unknown.variants = {"basline"};
  CHECK_THAT(PlanError(kPlan, unknown), Catch::StartsWith("--variant: no variant \"basline\"; did you mean \"baseline\"?"));
}

TEST_CASE("an error in a variant names the variant's path", "[experiment]") {
  CHECK_THAT(PlanError(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"},
      "variants": {"a": {}, "b": {"agent": {"network": {"bodyy": "mlp"}}}}})"),
             Catch::StartsWith("/variants/b/agent/network/bodyy: unknown key; did you mean \"body\"?"));
  // An error in the base is reported at the base's path.
  CHECK_THAT(PlanError(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "budget": {"num_envs": 0},
      "variants": {"a": {}}})"),
             Catch::StartsWith("/budget/num_envs: expected an integer in [1, 4096], got 0"));
  CHECK_THAT(PlanError(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "variants": {"a/b": {}}})"),
             Catch::StartsWith("/variants/a~1b: \"a/b\" is used as a folder name"));
  CHECK_THAT(PlanError(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"}, "variants": []})"),
             Catch::StartsWith("/variants: expected an object of named merge patches"));
}

TEST_CASE("compare: the pairs name the file's variants, and survive into each run's config", "[experiment]") {
  Json doc = ParseJson(kPlan, "p.json");
  doc["compare"] = Json::parse(R"([["infobot", "baseline"], ["zero_kl", "no_z"]])");
  const Plan plan = LoadPlan(doc);
  for (const auto& e : plan.variants) {
    INFO(e.variant);
    CHECK(e.compare == std::vector<std::pair<std::string, std::string>>{{"infobot", "baseline"}, {"zero_kl", "no_z"}});
    const Json run = e.RunConfig(0);
    CHECK(run["compare"] == doc["compare"]);  // what the report reads
    CHECK(LoadExperiment(run).resolved == run);
    CHECK(LoadPlan(run).variants[0].resolved == run);  // one variant: the other names are not its file's
  }
  const Plan back = LoadPlan(PlanToJson(plan));
  REQUIRE(back.variants.size() == plan.variants.size());
  for (size_t i = 0; i < plan.variants.size(); ++i) CHECK(back.variants[i].resolved == plan.variants[i].resolved);
  // Without "compare" the resolved config has no such key (and the report compares nothing).
  CHECK_FALSE(LoadPlan(ParseJson(kPlan, "p.json")).variants[0].resolved.contains("compare"));
  // A name that is not a variant: at the pair's path, with the names there are.
  doc["compare"] = Json::parse(R"([["infobot", "baseline"], ["zero_kl", "basline"]])");
  CHECK_THAT(PlanError(doc.dump()), Catch::StartsWith("/compare/1: no variant \"basline\"; did you mean \"baseline\"? "
                                                      "(variants: \"baseline\", \"infobot\", \"no_z\", \"zero_kl\")"));
  // A variant's own "compare" is reported in the variant; --variant does not hide the others.
  CHECK_THAT(PlanError(R"({"name": "x", "scenario": {"name": "gridworld/tmaze"},
      "variants": {"a": {"compare": [["a", "other"]]}, "b": {}}})"),
             Catch::StartsWith("/variants/a/compare/0: no variant \"other\" (variants: \"a\", \"b\")"));
  PlanOptions only;
  only.variants = {"infobot"};
  doc["compare"] = Json::parse(R"([["infobot", "baseline"]])");
  CHECK(LoadPlan(doc, only).variants.size() == 1);
  // "efficiency": copied into every run's config; its reference must be a variant of the file.
  doc["efficiency"] = Json::parse(R"({"metric": "success", "reference": "infobot"})");
  const Json run = LoadPlan(doc).variants[0].resolved;
  CHECK(run["efficiency"] == Json::parse(R"({"metric": "success", "reference": "infobot", "fraction": 0.9})"));
  doc["efficiency"]["reference"] = "infobt";
  CHECK_THAT(PlanError(doc.dump()), Catch::StartsWith("/efficiency/reference: no variant \"infobt\"; did you mean \"infobot\"?"));
  doc["efficiency"] = Json::parse(R"({"metric": "success", "reference": "infobot", "fraction": 1.5})");
  CHECK_THAT(PlanError(doc.dump()), Catch::StartsWith("/efficiency/fraction:"));
  doc["efficiency"] = Json::parse(R"({"reference": "infobot"})");
  CHECK_THAT(PlanError(doc.dump()), Catch::StartsWith("/efficiency/metric: missing required key"));
  doc.erase("efficiency");
  // "headline": copied into every run's config, names distinct.
  doc["headline"] = Json::parse(R"(["eval/train/success", "kl"])");
  CHECK(LoadPlan(doc).variants[0].resolved["headline"] == doc["headline"]);
  doc["headline"] = Json::parse(R"(["kl", "kl"])");
  CHECK_THAT(PlanError(doc.dump()), Catch::StartsWith("/headline/1: \"kl\" is listed twice"));
  doc["headline"] = Json::parse(R"(["kl", 3])");
  CHECK_THAT(PlanError(doc.dump()), Catch::StartsWith("/headline/1: expected a metric name"));
}
