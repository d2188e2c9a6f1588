// tests/particles/reference_test.cpp — particles/reference and particles/speaker_listener against
// MPE's rules: observation layout, the goal colour, the reward, utterances and the delivery mask,
// the action mapping, episode length and bad input.
#include <catch2/catch.hpp>

#include <cmath>

#include "core/error.h"
#include "scenarios/scenario.h"
#include "scenarios/vector_env.h"

using namespace infobot;
using namespace infobot::scenarios;

namespace {

// MPE's landmark colours for simple_reference, by landmark index.
int ColourIndex(const float* rgb) {
  for (int l = 0; l < 3; ++l)
    if (rgb[l] == 0.75f) return l;
  return -1;
}

}  // namespace

TEST_CASE("particles/reference: spaces and MPE's 21-vector layout", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/reference", Json{{"message_channel", "observation"}});
  const ScenarioInfo& in = s->info();
  REQUIRE(in.num_agents() == 2);
  CHECK(in.agents[0].observation.size() == 21);
  CHECK(in.agents[0].goal.size() == 0);
  CHECK(in.agents[0].discrete_actions.nvec() == std::vector<int32_t>{5, 10});
  CHECK(in.max_episode_steps == 25);
  const ScenarioPtr g = MakeScenario("particles/reference");
  CHECK(g->info().agents[1].observation.size() == 11);
  CHECK(g->info().agents[1].goal.size() == 10);
  const ScenarioPtr silent = MakeScenario("particles/reference", Json{{"silence", true}, {"movement", "continuous"}});
  CHECK(silent->info().agents[0].discrete_actions.nvec() == std::vector<int32_t>{11});
  CHECK(silent->info().agents[0].continuous_actions.size() == 2);
}

TEST_CASE("particles/reference: reward is -sum of the other agent's squared distance to its target", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/reference");
  VectorEnv env(s, 3, 21);
  env.Reset();
  Rng rng(1);
  for (int t = 0; t < 60; ++t) {
    for (int i = 0; i < 3 * 2; ++i) {
      env.discrete_actions()[2 * i] = static_cast<int32_t>(rng.UniformInt(5));
      env.discrete_actions()[2 * i + 1] = static_cast<int32_t>(rng.UniformInt(10));
    }
    env.Step();
    if (env.episode_done()[0]) continue;  // obs already belong to the next episode
    for (int i = 0; i < 3; ++i) {
      const float* o = env.obs() + i * 22;
      double r = 0.0;
      for (int k = 0; k < 2; ++k) {
        const float* own = o + 11 * k;
        const float* other = o + 11 * (1 - k);
        const int target = ColourIndex(own + 8);  // the landmark the OTHER agent must reach
        REQUIRE(target >= 0);
        const double dx = other[2 + 2 * target], dy = other[3 + 2 * target];
        r -= dx * dx + dy * dy;
      }
      CHECK(env.reward()[2 * i] == Approx(r).epsilon(1e-5));
      CHECK(env.reward()[2 * i + 1] == env.reward()[2 * i]);
    }
  }
}

TEST_CASE("particles/reference: utterances reach the other agent after the step; withheld reads zeros", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/reference", Json{{"silence", true}});
  VectorEnv env(s, 1, 4);
  env.Reset();
  for (int k = 0; k < 20; ++k) CHECK(env.goal()[k] == 0.f);  // utterances start at zero
  int32_t* a = env.discrete_actions();
  a[0] = 0, a[1] = 7;   // agent 0 says 7
  a[2] = 0, a[3] = 10;  // agent 1 is silent (index V)
  env.Step();
  const float* g = env.goal();
  for (int k = 0; k < 10; ++k) CHECK(g[k] == 0.f);                         // agent 0 hears agent 1: silent
  for (int k = 0; k < 10; ++k) CHECK(g[10 + k] == (k == 7 ? 1.f : 0.f));   // agent 1 hears agent 0's 7
  // Withhold agent 0's message from agent 1: delivery[listener 1][speaker 0] = 0.
  env.delivery()[1 * 2 + 0] = 0;
  a[1] = 3;
  env.Step();
  for (int k = 0; k < 10; ++k) CHECK(env.goal()[10 + k] == 0.f);
  env.delivery()[1 * 2 + 0] = 1;
  env.Step();
  CHECK(env.goal()[10 + 3] == 1.f);
}

TEST_CASE("particles/reference: discrete moves follow MPE (1 +x, 2 -x, 3 +y, 4 -y); continuous clips", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/reference");
  for (int move = 0; move < 5; ++move) {
    VectorEnv env(s, 1, 2);
    env.Reset();
    env.discrete_actions()[0] = move;
    env.Step();
    const float ex[5] = {0, 0.5f, -0.5f, 0, 0}, ey[5] = {0, 0, 0, 0.5f, -0.5f};
    CHECK(env.obs()[0] == Approx(ex[move]).margin(1e-6));
    CHECK(env.obs()[1] == Approx(ey[move]).margin(1e-6));
  }
  const ScenarioPtr c = MakeScenario("particles/reference", Json{{"movement", "continuous"}});
  VectorEnv env(c, 1, 2);
  env.Reset();
  env.continuous_actions()[0] = 7.f;   // clipped to 1
  env.continuous_actions()[1] = -0.5f;
  env.Step();
  CHECK(env.obs()[0] == Approx(0.5f).margin(1e-6));
  CHECK(env.obs()[1] == Approx(-0.25f).margin(1e-6));
}

TEST_CASE("particles/reference: episodes last 25 steps; bad actions name the instance and agent", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/reference", Json{{"movement", "continuous"}});
  VectorEnv env(s, 2, 1);
  env.Reset();
  for (int t = 1; t <= 25; ++t) {
    env.Step();
    CHECK(env.terminated()[0] == 0);
    CHECK(env.truncated()[0] == (t == 25 ? 1 : 0));
  }
  env.continuous_actions()[1 * 4 + 2 + 1] = std::nanf("");  // instance 1, agent 1, component 1
  REQUIRE_THROWS_WITH(env.Step(), Catch::Contains("instance 1, agent 1 (agent_1)") && Catch::Contains("not finite"));
  env.continuous_actions()[1 * 4 + 2 + 1] = 0.f;
  env.discrete_actions()[1 * 2 + 0] = 10;  // speak index out of [0, 9]
  REQUIRE_THROWS_WITH(env.Step(), Catch::Contains("instance 1, agent 0 (agent_0)") && Catch::Contains("outside [0, 9]"));
}

TEST_CASE("particles/reference: parameters are validated", "[particles]") {
  REQUIRE_THROWS_WITH(MakeScenario("particles/reference", Json{{"vocab", 3}}),
                      Catch::Contains("/scenario/params/vocab") && Catch::Contains("vocab_size"));
  REQUIRE_THROWS_WITH(MakeScenario("particles/reference", Json{{"contacts", "rigid"}}),
                      Catch::Contains("/scenario/params/contacts") && Catch::Contains("box2d"));
  REQUIRE_THROWS_WITH(MakeScenario("particles/reference", Json{{"walls", 0.5}}),
                      Catch::Contains("/scenario/params/walls") && Catch::Contains("at least 1.05"));
  REQUIRE_THROWS_WITH(MakeScenario("particles/reference", Json{{"contacts", "box2d"}, {"damping", 0.0}}),
                      Catch::Contains("/scenario/params/max_speed") && Catch::Contains("unbounded"));
  CHECK_NOTHROW(MakeScenario("particles/reference", Json{{"contacts", "box2d"}, {"damping", 0.0}, {"max_speed", 2.0}}));
}

TEST_CASE("particles/speaker_listener: MPE's roles, observation and reward", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/speaker_listener");
  const ScenarioInfo& in = s->info();
  REQUIRE(in.num_agents() == 2);
  CHECK(in.agents[0].name == "speaker");
  CHECK(in.agents[0].observation.size() == 3);
  CHECK(in.agents[0].discrete_actions.nvec() == std::vector<int32_t>{3});
  CHECK(in.agents[1].observation.size() == 8);
  CHECK(in.agents[1].goal.size() == 3);
  CHECK(in.agents[1].discrete_actions.nvec() == std::vector<int32_t>{5});
  VectorEnv env(s, 1, 9);
  env.Reset();
  const float goal_rgb[3][3] = {{0.65f, 0.15f, 0.15f}, {0.15f, 0.65f, 0.15f}, {0.15f, 0.15f, 0.65f}};
  int goal = -1;
  for (int l = 0; l < 3; ++l)
    if (env.obs()[0] == goal_rgb[l][0] && env.obs()[1] == goal_rgb[l][1] && env.obs()[2] == goal_rgb[l][2]) goal = l;
  REQUIRE(goal >= 0);
  env.discrete_actions()[0] = 2;  // the speaker says 2
  env.discrete_actions()[1] = 1;  // the listener moves +x
  env.Step();
  const float* listener = env.obs() + 3;
  CHECK(listener[0] == Approx(0.5f).margin(1e-6));
  const double dx = listener[2 + 2 * goal], dy = listener[3 + 2 * goal];
  // MPE: each agent's reward() is -d^2 of the listener to the goal; the world is collaborative
  // (shared_reward in multiagent/environment.py), so every agent gets the sum over the two agents.
  const double per_agent = -(dx * dx + dy * dy);
  CHECK(env.reward()[0] == Approx(2 * per_agent).epsilon(1e-5));
  CHECK(env.reward()[1] == env.reward()[0]);
  CHECK(env.goal()[2] == 1.f);  // the listener heard symbol 2
  CHECK(env.goal()[0] == 0.f);
}
