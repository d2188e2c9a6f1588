// tests/scenarios/vector_env_test.cpp — batching, action checks, truncation and the auto-reset rule.
#include "scenarios/vector_env.h"

#include <catch2/catch.hpp>

#include "gridworld/tmaze.h"

using namespace infobot;
using namespace infobot::scenarios;

TEST_CASE("out-of-range discrete actions name the instance and the agent", "[vector_env]") {
  VectorEnv env(MakeScenario("gridworld/tmaze"), 3, 7);
  env.Reset();
  env.discrete_actions()[2] = 4;
  CHECK_THROWS_WITH(env.Step(), Catch::Contains("instance 2, agent 0 (agent)") && Catch::Contains("is 4, outside [0, 3]"));
  env.discrete_actions()[2] = -1;
  CHECK_THROWS_AS(env.Step(), RuntimeError);
}

TEST_CASE("truncation at max_episode_steps, with the same-step auto-reset", "[vector_env]") {
  // Walking down into the wall at the foot never ends the episode: it must be truncated.
  auto s = MakeScenario("gridworld/tmaze", Json::parse(R"({"max_steps": 6})"));
  VectorEnv env(s, 2, 1);
  env.Reset();
  const std::vector<float> first(env.obs(), env.obs() + s->info().obs_size());
  for (int t = 1; t <= 6; ++t) {
    env.discrete_actions()[0] = 2;  // down: a wall at the foot
    env.discrete_actions()[1] = 0;  // up
    env.Step();
    CHECK(env.elapsed_steps()[0] == (t < 6 ? t : 0));
    if (t < 6) CHECK_FALSE(env.episode_done()[0]);
  }
  CHECK(env.truncated()[0]);
  CHECK_FALSE(env.terminated()[0]);
  CHECK(env.episode_done()[0]);
  CHECK(env.episode_length()[0] == 6);
  CHECK(env.episode_return()[0] == 0.f);
  // final_obs holds the last observation of the ended episode; obs already holds the new episode's first.
  const int n = s->info().obs_size();
  CHECK(std::vector<float>(env.final_obs(), env.final_obs() + n) == first);
  CHECK(std::vector<float>(env.obs(), env.obs() + n) == first);
}

TEST_CASE("an episode that terminates on its last allowed step is terminated and truncated", "[vector_env]") {
  // corridor 1, arm 1, max_steps 2: up then left reaches an end on the last allowed step.
  auto s = MakeScenario("gridworld/tmaze", Json::parse(R"({"corridor_length": 1, "arm_length": 1, "max_steps": 2})"));
  VectorEnv env(s, 1, 3);
  env.Reset();
  env.discrete_actions()[0] = 0;
  env.Step();
  env.discrete_actions()[0] = 3;
  env.Step();
  CHECK(env.terminated()[0]);
  CHECK(env.truncated()[0]);  // Gymnasium's and MiniGrid's convention
  CHECK_FALSE(env.TimeLimitEnd(0));  // not bootstrapped: the episode did end
  CHECK(env.episode_length()[0] == 2);
}

TEST_CASE("a saved generator state of all zeros is refused (xoshiro256 would return 0 forever)", "[vector_env]") {
  // Found by fuzz/env_state_fuzz.cpp: such a state hung the next Reset in UniformInt's rejection loop.
  StateWriter w;
  for (int i = 0; i < 4; ++i) w.Put(uint64_t{0});
  StateReader r(w.bytes.data(), w.bytes.size());
  Rng rng(1);
  CHECK_THROWS_WITH(r.GetRng(rng), Catch::Contains("random generator state is all zeros"));
  StateWriter ok;
  ok.PutRng(Rng(5));
  StateReader r2(ok.bytes.data(), ok.bytes.size());
  CHECK_NOTHROW(r2.GetRng(rng));
  CHECK(rng.Next() == Rng(5).Next());
}
