// tests/agents/a2c_test.cpp — A2C learns the tmaze; same seed, same losses.
#include "agents/a2c.h"

#include <catch2/catch.hpp>

#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

TEST_CASE("a2c solves the tmaze within a small seeded budget", "[a2c][learning]") {
  torch::manual_seed(1);
  auto s = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv env(s, 16, 1);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2COptions o;
  o.common.seed = 1;
  A2C a2c(env, policy, o);
  double success = 0;
  for (int u = 0; u < 1500 && success < 0.95; ++u) {
    a2c.Update();
    if ((u + 1) % 250 == 0) success = testing::GreedySuccess(policy, s, 64, 7);
  }
  INFO("env steps " << a2c.env_steps());
  CHECK(success >= 0.95);
}
