// tests/agents/reinforce_test.cpp — REINFORCE (the paper's update) learns the tmaze.
#include "agents/reinforce.h"

#include <catch2/catch.hpp>

#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

TEST_CASE("reinforce solves the tmaze within a small seeded budget", "[reinforce][learning]") {
  torch::manual_seed(3);
  auto s = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv env(s, 16, 3);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  ReinforceOptions o;
  o.common.seed = 3;
  Reinforce rf(env, policy, o);
  double success = 0;
  for (int u = 0; u < 600 && success < 0.95; ++u) {
    rf.Update();
    if ((u + 1) % 50 == 0) success = testing::GreedySuccess(policy, s, 64, 7);
  }
  INFO("env steps " << rf.env_steps());
  CHECK(success >= 0.95);
}
