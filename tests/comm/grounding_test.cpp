// tests/comm/grounding_test.cpp — the utterance statistics against hand-computed values, and an
// evaluation of a mordatch policy that fills them from the scenario's labels.
#include <catch2/catch.hpp>
#include <cmath>

#include "agents/env_tensors.h"
#include "agents/evaluate.h"
#include "comm/grounding.h"
#include "scenarios/vector_env.h"

using namespace infobot;

TEST_CASE("utterance statistics: entropy, mutual information and grounding by hand", "[comm]") {
  comm::UtteranceCounts u;
  u.label_names = {"colour"};
  u.label_values = {{"red", "blue"}};
  u.vocab = 2;
  u.symbol = {50, 50};
  u.spoken = 100;
  u.joint = {{50, 0, 0, 50}};  // value * vocab + symbol: red always says 0, blue always 1
  CHECK(u.Entropy() == Approx(std::log(2.0)));
  CHECK(u.MutualInformation(0) == Approx(std::log(2.0)));
  CHECK_THAT(u.GroundingTable(), Catch::Contains("| 0 | 50 | red (1.00) |") && Catch::Contains("| 1 | 50 | blue (1.00) |"));
  u.joint = {{25, 25, 25, 25}};  // independent
  CHECK(u.MutualInformation(0) == Approx(0.0).margin(1e-12));
  // 3:1 split of one symbol: I = H(U) - H(U | V) by hand.
  u.symbol = {75, 25};
  u.joint = {{50, 0, 25, 25}};  // red: 50 x "0"; blue: 25 x "0", 25 x "1"
  const double hu = -(0.75 * std::log(0.75) + 0.25 * std::log(0.25));
  const double hu_given_v = 0.5 * 0.0 + 0.5 * std::log(2.0);
  CHECK(u.Entropy() == Approx(hu));
  CHECK(u.MutualInformation(0) == Approx(hu - hu_given_v));
}

TEST_CASE("evaluation counts utterances against the speakers' goals (mordatch)", "[comm]") {
  auto s = scenarios::MakeScenario("particles/mordatch");
  scenarios::VectorEnv env(s, 2, 0);
  torch::manual_seed(3);
  agents::Policy policy(agents::EnvTensors(env).shape(), agents::NetworkOptions{});
  agents::EvalOptions o;
  o.episodes = 4;
  o.num_envs = 2;
  o.greedy = false;
  auto u = comm::UtteranceCounts::For(s->info());
  o.on_actions = [&u](const scenarios::VectorEnv& e, const int64_t* d, int64_t k) { u.Count(e, d, k); };
  agents::Evaluate(policy, s, o);
  REQUIRE_FALSE(u.empty());
  CHECK(u.vocab == 20);
  CHECK(u.label_names == std::vector<std::string>{"goal_type", "goal_colour", "goal_shape"});
  CHECK(u.spoken + u.silent == 4 * 32 * 3);  // every agent-step of the 4 episodes (2 instances x 2)
  int64_t type_total = 0;
  for (int64_t c : u.joint[0]) type_total += c;
  CHECK(type_total == u.spoken);  // every agent has a goal type
  int64_t colour_total = 0;
  for (int64_t c : u.joint[1]) colour_total += c;
  CHECK(colour_total < u.spoken);  // "nothing" goals have no colour
  CHECK(u.Entropy() > 2.0);        // an untrained policy babbles
  CHECK(u.MutualInformation(0) < 0.1);
}
