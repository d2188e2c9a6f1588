// tests/particles/mordatch_test.cpp — particles/mordatch: the observation layout, the reward of each
// goal type recomputed from the observations, the derangement of targets, the train / test split,
// gaze, costs, messages and the delivery mask, metrics and parameter rules.
#include <catch2/catch.hpp>

#include <cmath>
#include <set>
#include <tuple>

#include "particles/mordatch.h"
#include "core/error.h"
#include "scenarios/scenario.h"
#include "scenarios/vector_env.h"

using namespace infobot;
using namespace infobot::scenarios;

namespace {

// Default layout: N 3, M 3, C 3, S 2, V 20 -> observation 47, goal 40.
constexpr int kN = 3, kObs = 47, kLandmark = 4, kLen = 7, kOthers = 25, kGoal = 37;

int ArgMax(const float* v, int n) {
  int best = -1;
  for (int k = 0; k < n; ++k)
    if (v[k] == 1.f) best = k;
  return best;
}

struct Decoded {
  int type, target, colour, shape;
};

Decoded DecodeGoal(const float* obs_row, int agent) {
  const float* q = obs_row + agent * kObs + kGoal;
  Decoded d;
  d.type = ArgMax(q, 3);
  const int rel = ArgMax(q + 3, kN - 1);
  d.target = rel < agent ? rel : rel + 1;
  d.colour = ArgMax(q + 3 + kN - 1, 3);
  d.shape = ArgMax(q + 3 + kN - 1 + 3, 2);
  return d;
}

// The goal error recomputed from the TARGET agent's own observation.
double Error(const float* obs_row, const Decoded& g) {
  const float* o = obs_row + g.target * kObs;
  if (g.type == 2) return std::hypot(o[0], o[1]);
  for (int l = 0; l < 3; ++l) {
    const float* e = o + kLandmark + l * kLen;
    if (e[2 + g.colour] != 1.f || e[5 + g.shape] != 1.f) continue;
    if (g.type == 0) return std::hypot(e[0], e[1]);
    const double gaze = std::atan2(o[3], o[2]);
    return 1.0 - std::cos(gaze - std::atan2(e[1], e[0]));
  }
  FAIL("goal landmark not among the target's landmarks");
  return 0;
}

void RandomActions(VectorEnv& env, Rng& rng) {
  const auto& nvec = env.info().agents[0].discrete_actions.nvec();
  int32_t* a = env.discrete_actions();
  for (int i = 0; i < env.num_envs() * kN; ++i)
    for (int32_t n : nvec) *a++ = static_cast<int32_t>(rng.UniformInt(static_cast<uint32_t>(n)));
}

}  // namespace

TEST_CASE("particles/mordatch: spaces and layout with the defaults", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/mordatch");
  const ScenarioInfo& in = s->info();
  REQUIRE(in.num_agents() == 3);
  CHECK(in.agents[0].observation.size() == kObs);
  CHECK(in.agents[0].goal.size() == 40);
  CHECK(in.agents[0].discrete_actions.nvec() == std::vector<int32_t>{5, 21, 8});
  CHECK(in.max_episode_steps == 32);
  const ScenarioPtr c = MakeScenario("particles/mordatch", Json{{"movement", "continuous"}, {"gaze", "continuous"},
                                                                 {"message_channel", "observation"}});
  CHECK(c->info().agents[0].discrete_actions.nvec() == std::vector<int32_t>{21});
  CHECK(c->info().agents[0].continuous_actions.size() == 3);
  CHECK(c->info().agents[0].observation.size() == kObs + 40);
  CHECK(c->info().agents[0].goal.size() == 0);
}

TEST_CASE("particles/mordatch: the reward is minus the mean goal error, per goal type", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/mordatch", Json{{"split", "all"}});
  VectorEnv env(s, 8, 3);
  env.Reset();
  Rng rng(9);
  int seen[3] = {0, 0, 0};
  for (int t = 0; t < 200; ++t) {
    RandomActions(env, rng);
    env.Step();
    for (int i = 0; i < 8; ++i) {
      if (env.episode_done()[i]) continue;
      const float* row = env.obs() + i * kN * kObs;
      double err = 0;
      for (int k = 0; k < kN; ++k) {
        const Decoded g = DecodeGoal(row, k);
        ++seen[g.type];
        err += Error(row, g);
      }
      for (int k = 0; k < kN; ++k) REQUIRE(env.reward()[i * kN + k] == Approx(-err / kN).margin(1e-4));
    }
  }
  for (int t = 0; t < 3; ++t) CHECK(seen[t] > 200);  // every goal type was exercised
}

TEST_CASE("particles/mordatch: goals are about another agent, every agent the target of one goal", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/mordatch", Json{{"num_agents", 5}, {"num_landmarks", 4}});
  VectorEnv env(s, 1, 17);
  const int obs = s->info().agents[0].observation.size();
  const int goal_off = 4 + 4 * 7 + 6 * 4;
  for (int e = 0; e < 300; ++e) {
    env.Reset();
    int hits[5] = {0, 0, 0, 0, 0};
    for (int k = 0; k < 5; ++k) {
      const float* q = env.obs() + k * obs + goal_off + 3;
      const int rel = ArgMax(q, 4);
      REQUIRE(rel >= 0);
      ++hits[rel < k ? rel : rel + 1];
    }
    for (int k = 0; k < 5; ++k) REQUIRE(hits[k] == 1);
  }
}

TEST_CASE("particles/mordatch: train and test compositions are disjoint and together cover all", "[particles]") {
  using Comp = std::tuple<int, int, int>;
  auto collect = [](const std::string& split) {
    const ScenarioPtr s = MakeScenario("particles/mordatch", Json{{"split", split}});
    VectorEnv env(s, 1, 5);
    std::set<Comp> comps;
    for (int e = 0; e < 1500; ++e) {
      env.Reset();
      for (int k = 0; k < kN; ++k) {
        const Decoded g = DecodeGoal(env.obs(), k);
        if (g.type == 2) {
          REQUIRE(g.colour == -1);  // "nothing" names no landmark
          continue;
        }
        REQUIRE(g.colour >= 0);
        REQUIRE(g.shape >= 0);
        comps.insert({g.type, g.colour, g.shape});
      }
    }
    return comps;
  };
  const std::set<Comp> train = collect("train"), test = collect("test"), all = collect("all");
  for (const Comp& c : train) CHECK_FALSE(particles::IsTestComposition(std::get<0>(c), std::get<1>(c), std::get<2>(c)));
  for (const Comp& c : test) CHECK(particles::IsTestComposition(std::get<0>(c), std::get<1>(c), std::get<2>(c)));
  CHECK(train.size() == 8);
  CHECK(test.size() == 4);
  CHECK(all.size() == 12);
  // The documented test set.
  CHECK(test == std::set<Comp>{{0, 0, 0}, {0, 2, 1}, {1, 1, 1}, {1, 2, 0}});
  // Every (type, colour), (type, shape) and (colour, shape) pair still occurs in training.
  for (int t = 0; t < 2; ++t)
    for (int c = 0; c < 3; ++c)
      for (int sh = 0; sh < 2; ++sh) {
        bool tc = false, ts = false, cs = false;
        for (const Comp& x : train) {
          tc = tc || (std::get<0>(x) == t && std::get<1>(x) == c);
          ts = ts || (std::get<0>(x) == t && std::get<2>(x) == sh);
          cs = cs || (std::get<1>(x) == c && std::get<2>(x) == sh);
        }
        CHECK((tc && ts && cs));
      }
}

TEST_CASE("particles/mordatch: gaze actions, messages and the delivery mask", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/mordatch");
  VectorEnv env(s, 1, 2);
  env.Reset();
  int32_t* a = env.discrete_actions();
  for (int k = 0; k < kN; ++k) {
    a[3 * k] = 0;       // no move
    a[3 * k + 1] = 20;  // silent
    a[3 * k + 2] = 3 + k;
  }
  a[1] = 5;                       // agent 0 says 5
  env.delivery()[2 * kN + 0] = 0;  // ... withheld from agent 2
  env.Step();
  for (int k = 0; k < kN; ++k) {
    const double angle = (3 + k) * M_PI / 4;
    CHECK(env.obs()[k * kObs + 2] == Approx(std::cos(angle)).margin(1e-6));
    CHECK(env.obs()[k * kObs + 3] == Approx(std::sin(angle)).margin(1e-6));
  }
  const float* g = env.goal();  // [agent][speaker slot q][V]
  CHECK(g[1 * 40 + 0 * 20 + 5] == 1.f);  // agent 1 hears agent 0 (slot 0) say 5
  for (int v = 0; v < 20; ++v) {
    CHECK(g[2 * 40 + 0 * 20 + v] == 0.f);  // withheld from agent 2
    CHECK(g[0 * 40 + 0 * 20 + v] == 0.f);  // agent 0 hears agent 1: silent
  }
  // Another agent's gaze appears in the others block.
  CHECK(env.obs()[0 * kObs + kOthers + 4] == Approx(std::cos(4 * M_PI / 4)).margin(1e-6));
}

TEST_CASE("particles/mordatch: costs, metrics and the episode return", "[particles]") {
  auto run = [](double move_cost, double say_cost, float* reward_sum, std::vector<float>* metrics) {
    const ScenarioPtr s = MakeScenario("particles/mordatch", Json{{"movement_cost", move_cost}, {"utterance_cost", say_cost}});
    VectorEnv env(s, 1, 8);
    env.Reset();
    *reward_sum = 0;
    for (int t = 0; t < 32; ++t) {
      int32_t* a = env.discrete_actions();
      for (int k = 0; k < kN; ++k) {
        a[3 * k] = 1 + (t + k) % 4;                 // always moving (|u| = 1)
        a[3 * k + 1] = k == 0 ? 20 : (t % 20);      // agents 1 and 2 speak, agent 0 is silent
        a[3 * k + 2] = t % 8;
      }
      env.Step();
      *reward_sum += env.reward()[0];
    }
    REQUIRE(env.episode_done()[0]);
    const int m = static_cast<int>(s->info().metric_names.size());
    metrics->assign(env.episode_metrics(), env.episode_metrics() + m);
    CHECK(env.episode_return()[0] == Approx(*reward_sum).epsilon(1e-5));
  };
  float free_sum, cost_sum;
  std::vector<float> m0, m1;
  run(0.0, 0.0, &free_sum, &m0);
  run(0.1, 0.3, &cost_sum, &m1);
  // Same trajectory; each step costs 0.1 * 1 (all move) + 0.3 * 2/3 (two of three speak).
  CHECK(cost_sum == Approx(free_sum - 32 * (0.1 + 0.3 * 2.0 / 3.0)).epsilon(1e-4));
  // Metrics: physical_reward, three parts, three shares, utterance_rate.
  CHECK(m0[0] == Approx(free_sum / 32).epsilon(1e-4));
  CHECK(m1[0] == Approx(m0[0]).epsilon(1e-6));  // costs are not physical
  CHECK(m0[1] + m0[2] + m0[3] == Approx(m0[0]).epsilon(1e-5));
  CHECK(m0[4] + m0[5] + m0[6] == Approx(1.0).epsilon(1e-6));
  CHECK(m0[7] == Approx(2.0 / 3.0).epsilon(1e-6));
}

TEST_CASE("particles/mordatch: solid landmarks keep their slot's shape", "[particles]") {
  const ScenarioPtr s = MakeScenario("particles/mordatch", Json{{"solid_landmarks", true}, {"num_shapes", 3},
                                                                 {"num_landmarks", 4}});
  const int obs = s->info().agents[0].observation.size();
  const int len = 2 + 3 + 3;
  VectorEnv env(s, 1, 3);
  for (int e = 0; e < 50; ++e) {
    env.Reset();
    for (int l = 0; l < 4; ++l) REQUIRE(ArgMax(env.obs() + 4 + l * len + 5, 3) == l % 3);
    (void)obs;
  }
}

TEST_CASE("particles/mordatch: parameter rules", "[particles]") {
  REQUIRE_THROWS_WITH(MakeScenario("particles/mordatch", Json{{"num_landmarks", 7}}),
                      Catch::Contains("/scenario/params/num_landmarks") && Catch::Contains("at most num_colours * num_shapes = 6"));
  REQUIRE_THROWS_WITH(MakeScenario("particles/mordatch", Json{{"num_colours", 1}, {"num_shapes", 1}, {"num_landmarks", 1},
                                                              {"split", "test"}}),
                      Catch::Contains("/scenario/params/split") && Catch::Contains("\"split\": \"all\""));
  REQUIRE_THROWS_WITH(MakeScenario("particles/mordatch", Json{{"num_agents", 7}}),
                      Catch::Contains("/scenario/params/num_agents"));
  REQUIRE_THROWS_WITH(MakeScenario("particles/mordatch", Json{{"accel", 100.0}}),
                      Catch::Contains("/scenario/params/max_speed") && Catch::Contains("Box2D"));
  CHECK_NOTHROW(MakeScenario("particles/mordatch", Json{{"accel", 100.0}, {"contacts", "none"}}));
}
