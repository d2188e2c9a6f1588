// tests/gridworld/tmaze_test.cpp — the T-maze's rules, each pinned.
#include "gridworld/tmaze.h"

#include <catch2/catch.hpp>

#include "scenarios/vector_env.h"

using namespace infobot;
using namespace infobot::scenarios;

namespace {
enum { kUp = 0, kRight = 1, kDown = 2, kLeft = 3 };
int Cell(const VectorEnv& env) {
  const int n = env.info().obs_size();
  for (int k = 0; k < n; ++k)
    if (env.obs()[k] == 1.f) return k;
  return -1;
}
void Act(VectorEnv& env, int a) {
  env.discrete_actions()[0] = a;
  env.Step();
}
}  // namespace

TEST_CASE("tmaze layout: start at the foot, walls stop moves, the junction joins the arms", "[tmaze]") {
  auto s = MakeScenario("gridworld/tmaze", Json::parse(R"({"corridor_length": 3, "arm_length": 2, "goal_side": "left"})"));
  const auto& t = static_cast<const gridworld::TMaze&>(*s);
  CHECK(t.num_cells() == 8);
  CHECK(s->info().agents[0].observation.size() == 8);
  VectorEnv env(s, 1, 0);
  env.Reset();
  CHECK(Cell(env) == t.CellIndex(2, 3));  // the foot
  Act(env, kDown);
  CHECK(Cell(env) == t.CellIndex(2, 3));  // wall below the foot
  Act(env, kLeft);
  CHECK(Cell(env) == t.CellIndex(2, 3));  // walls beside the stem
  Act(env, kUp);
  Act(env, kUp);
  Act(env, kUp);
  CHECK(Cell(env) == t.CellIndex(2, 0));  // the junction
  CHECK(t.IsJunction(2, 0));
  Act(env, kUp);
  CHECK(Cell(env) == t.CellIndex(2, 0));  // wall above the bar
  CHECK_FALSE(env.episode_done()[0]);
}

TEST_CASE("tmaze reward: goal end pays goal_reward, the other end wrong_reward, both terminate", "[tmaze]") {
  for (const char* side : {"left", "right"}) {
    for (int dir : {kLeft, kRight}) {
      auto s = MakeScenario("gridworld/tmaze", Json{{"corridor_length", 1},
                                                    {"arm_length", 1},
                                                    {"goal_side", side},
                                                    {"wrong_reward", -0.5},
                                                    {"step_cost", 0.01}});
      VectorEnv env(s, 1, 0);
      env.Reset();
      Act(env, kUp);
      CHECK(env.reward()[0] == Approx(-0.01));
      Act(env, dir);
      const bool correct = (dir == kLeft) == (std::string(side) == "left");
      CHECK(env.terminated()[0]);
      CHECK(env.reward()[0] == Approx((correct ? 1.0 : -0.5) - 0.01));
      CHECK(env.episode_metrics()[0] == (correct ? 1.f : 0.f));  // success
      CHECK(env.episode_metrics()[1] == (correct ? 0.f : 1.f));  // wrong_end
    }
  }
}

TEST_CASE("tmaze goal channel: relative position, or the side one-hot", "[tmaze]") {
  auto rel = MakeScenario("gridworld/tmaze", Json{{"corridor_length", 4}, {"arm_length", 2}, {"goal_side", "right"}});
  VectorEnv a(rel, 1, 0);
  a.Reset();
  CHECK(a.goal()[0] == Approx(0.5));   // (4 - 2) / 4
  CHECK(a.goal()[1] == Approx(-1.0));  // (0 - 4) / 4
  auto side = MakeScenario("gridworld/tmaze", Json{{"goal_channel", "side"}, {"goal_side", "left"}, {"observation", "coords"}});
  VectorEnv b(side, 1, 0);
  b.Reset();
  CHECK(b.goal()[0] == 1.f);
  CHECK(b.goal()[1] == 0.f);
  CHECK(b.obs()[0] == Approx(0.5));  // x = A of 2A
  CHECK(b.obs()[1] == Approx(1.0));  // the foot
}

TEST_CASE("tmaze random goal side: both sides drawn, about half each", "[tmaze]") {
  VectorEnv env(MakeScenario("gridworld/tmaze"), 64, 9);
  env.Reset();
  int left = 0;
  for (int i = 0; i < 64; ++i) left += env.goal()[i * 2] < 0;
  CHECK(left > 16);
  CHECK(left < 48);
}
