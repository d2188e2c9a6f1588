// tests/agents/ppo_test.cpp — PPO learns the tmaze (feedforward and recurrent).
#include "agents/ppo.h"

#include <catch2/catch.hpp>

#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {
double TrainPPO(const std::string& body, int max_updates, int64_t* steps) {
  torch::manual_seed(2);
  auto s = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv env(s, 16, 2);
  NetworkOptions net;
  net.body = body;
  Policy policy(testing::ShapeOf(env), net);
  PPOOptions o;
  o.common.seed = 2;
  o.common.lr = 1e-3;
  o.common.entropy_coef = 0.01;
  o.n_steps = 32;
  o.epochs = 4;
  o.minibatches = 4;
  PPO ppo(env, policy, o);
  double success = 0;
  for (int u = 0; u < max_updates && success < 0.95; ++u) {
    ppo.Update();
    if ((u + 1) % 10 == 0) success = testing::GreedySuccess(policy, s, 64, 7);
  }
  *steps = ppo.env_steps();
  return success;
}
}  // namespace

TEST_CASE("ppo solves the tmaze within a small seeded budget", "[ppo][learning]") {
  int64_t steps = 0;
  const double success = TrainPPO("mlp", 150, &steps);
  INFO("env steps " << steps);
  CHECK(success >= 0.95);
}

TEST_CASE("ppo with the gru body solves the tmaze", "[ppo][learning]") {
  int64_t steps = 0;
  const double success = TrainPPO("gru", 150, &steps);
  INFO("env steps " << steps);
  CHECK(success >= 0.95);
}
