// tests/scenarios/conformance_test.cpp — one suite over every registered scenario (default
// parameters): random rollouts stay in the declared spaces, values are finite, a seed fixes the
// trajectory and different seeds differ, a batch equals single instances, episodes end by the
// rules, a saved state continues exactly, a damaged state is refused or steps safely, and stepping
// allocates nothing.
#include <catch2/catch.hpp>
#include <algorithm>
#include <climits>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/rng.h"
#include "scenarios/scenario.h"
#include "scenarios/vector_env.h"
#include "tests/alloc_counter.h"

using namespace infobot;
using namespace infobot::scenarios;

namespace {

constexpr int kSteps = 2000;

// Random actions for instance i of `env` drawn from `rng`.
void RandomActions(VectorEnv& env, int i, Rng& rng) {
  const ScenarioInfo& in = env.info();
  int32_t* d = env.discrete_actions() + static_cast<size_t>(i) * in.discrete_size();
  float* c = env.continuous_actions() + static_cast<size_t>(i) * in.continuous_size();
  for (const auto& a : in.agents) {  // +-2 where a box is unbounded: past the usual [-1, 1]
    a.discrete_actions.Sample(rng, d);
    d += a.discrete_actions.size();
    a.continuous_actions.Sample(rng, c, 2.f);
    c += a.continuous_actions.size();
  }
}

uint64_t Fnv(uint64_t h, const void* data, size_t bytes) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < bytes; ++i) h = (h ^ p[i]) * 0x100000001B3ull;
  return h;
}

// Hash of instance i's observations, goals, rewards and ends over a random rollout.
uint64_t Rollout(const ScenarioPtr& s, int num_envs, uint64_t seed, int first_index, int steps,
                 std::vector<uint64_t>* per_instance) {
  VectorEnv env(s, num_envs, seed, first_index);
  const ScenarioInfo& in = s->info();
  std::vector<Rng> policy;
  for (int i = 0; i < num_envs; ++i) policy.emplace_back(SeedFor(99, static_cast<uint64_t>(first_index + i)));
  per_instance->assign(num_envs, 0xcbf29ce484222325ull);
  env.Reset();
  for (int t = 0; t < steps; ++t) {
    for (int i = 0; i < num_envs; ++i) RandomActions(env, i, policy[i]);
    env.Step();
    for (int i = 0; i < num_envs; ++i) {
      uint64_t& h = (*per_instance)[i];
      h = Fnv(h, env.obs() + static_cast<size_t>(i) * in.obs_size(), sizeof(float) * in.obs_size());
      h = Fnv(h, env.goal() + static_cast<size_t>(i) * in.goal_size(), sizeof(float) * in.goal_size());
      h = Fnv(h, env.reward() + static_cast<size_t>(i) * in.num_agents(), sizeof(float) * in.num_agents());
      h = Fnv(h, env.terminated() + i, 1);
      h = Fnv(h, env.truncated() + i, 1);
    }
  }
  uint64_t all = 0xcbf29ce484222325ull;
  for (uint64_t h : *per_instance) all = Fnv(all, &h, sizeof(h));
  return all;
}

}  // namespace

// One case over every registered scenario on purpose (about 125 lines): each section is one rule of
// the scenario API, run for every scenario.
TEST_CASE("conformance: every registered scenario", "[conformance]") {
  const auto names = Registry::Get().Names();
  REQUIRE_FALSE(names.empty());
  for (const auto& name : names) {
    DYNAMIC_SECTION(name) {
      const ScenarioPtr s = MakeScenario(name);
      const ScenarioInfo& in = s->info();
      INFO("scenario " << name);
      REQUIRE(in.name == name);
      REQUIRE(in.num_agents() >= 1);
      REQUIRE(in.max_episode_steps >= 1);
      REQUIRE(in.label_values.size() == in.label_names.size());
      for (const auto& a : in.agents) {
        REQUIRE(a.observation.kind() == Space::Kind::kBox);
        REQUIRE(a.goal.kind() == Space::Kind::kBox);
        REQUIRE(a.continuous_actions.kind() == Space::Kind::kBox);
        REQUIRE(a.discrete_actions.is_discrete());
        REQUIRE(a.discrete_actions.size() + a.continuous_actions.size() > 0);
      }

      SECTION("random rollouts stay in the spaces, values finite, episodes end by the rules") {
        const int B = 8;
        VectorEnv env(s, B, 11);
        Rng rng(5);
        env.Reset();
        std::vector<int> expected_elapsed(B, 0);
        int episodes = 0;
        // Past kSteps until an episode has ended (Freeway ends after 2,501 steps), at most 4 kSteps.
        for (int t = 0; t < kSteps || (episodes == 0 && t < 4 * kSteps); ++t) {
          for (int i = 0; i < B; ++i) RandomActions(env, i, rng);
          env.Step();
          for (int i = 0; i < B; ++i) {
            for (int a = 0; a < in.num_agents(); ++a) {
              const AgentSpec& spec = in.agents[a];
              const float* o = env.obs() + static_cast<size_t>(i) * in.obs_size() + in.obs_offset(a);
              const float* g = env.goal() + static_cast<size_t>(i) * in.goal_size() + in.goal_offset(a);
              REQUIRE(spec.observation.Contains(o));
              REQUIRE(spec.goal.Contains(g));
              REQUIRE(std::isfinite(env.reward()[i * in.num_agents() + a]));
              for (size_t l = 0; l < in.label_names.size(); ++l) {
                const int32_t v = env.labels()[(static_cast<size_t>(i) * in.num_agents() + a) * in.label_names.size() + l];
                REQUIRE(v >= -1);
                REQUIRE(v < static_cast<int32_t>(in.label_values[l].size()));
              }
            }
            ++expected_elapsed[i];
            REQUIRE(env.TimeLimitEnd(i) == (env.truncated()[i] && !env.terminated()[i]));
            REQUIRE(env.episode_done()[i] == (env.terminated()[i] || env.truncated()[i]));
            REQUIRE(bool(env.truncated()[i]) == (expected_elapsed[i] == in.max_episode_steps));
            REQUIRE(expected_elapsed[i] <= in.max_episode_steps);
            if (env.episode_done()[i]) {
              REQUIRE(env.episode_length()[i] == expected_elapsed[i]);
              REQUIRE(std::isfinite(env.episode_return()[i]));
              for (size_t m = 0; m < in.metric_names.size(); ++m)
                REQUIRE(std::isfinite(env.episode_metrics()[i * in.metric_names.size() + m]));
              expected_elapsed[i] = 0;
              ++episodes;
            }
            REQUIRE(env.elapsed_steps()[i] == expected_elapsed[i]);
          }
        }
        CHECK(episodes > 0);
      }

      SECTION("same seed, same trajectory; different seeds differ") {
        std::vector<uint64_t> a, b, c;
        CHECK(Rollout(s, 4, 1, 0, 500, &a) == Rollout(s, 4, 1, 0, 500, &b));
        if (in.deterministic)
          CHECK(Rollout(s, 4, 1, 0, 500, &a) == Rollout(s, 4, 2, 0, 500, &c));
        else
          CHECK(Rollout(s, 4, 1, 0, 500, &a) != Rollout(s, 4, 2, 0, 500, &c));
      }

      SECTION("a batch of B instances equals B single instances") {
        std::vector<uint64_t> batch, single;
        Rollout(s, 4, 3, 0, 300, &batch);
        for (int i = 0; i < 4; ++i) {
          Rollout(s, 1, 3, i, 300, &single);
          CHECK(single[0] == batch[i]);
        }
      }

      SECTION("a saved state continues the same trajectory in a fresh batch") {
        VectorEnv a(s, 3, 8);
        Rng policy(4);
        a.Reset();
        for (int t = 0; t < 37; ++t) {
          for (int i = 0; i < 3; ++i) RandomActions(a, i, policy);
          a.Step();
        }
        const std::vector<uint8_t> bytes = a.SaveState();
        Rng policy_b = policy;
        VectorEnv b(s, 3, 12345);  // another seed: everything must come from the saved state
        b.Reset();
        b.LoadState(bytes);
        for (int t = 0; t < 200; ++t) {
          for (int i = 0; i < 3; ++i) {
            RandomActions(a, i, policy);
            RandomActions(b, i, policy_b);
          }
          a.Step();
          b.Step();
          INFO("step " << t << " after the restore");
          REQUIRE(std::memcmp(a.obs(), b.obs(), sizeof(float) * 3 * in.obs_size()) == 0);
          // std::equal, not memcmp: a scenario without a goal channel has null goal buffers.
          REQUIRE(std::equal(a.goal(), a.goal() + 3 * in.goal_size(), b.goal()));
          REQUIRE(std::memcmp(a.reward(), b.reward(), sizeof(float) * 3 * in.num_agents()) == 0);
          // The episodes' ends and the metrics of those that end (a metric measured against a
          // saved quantity, such as the puddle world's quality, must come from the saved state).
          REQUIRE(std::memcmp(a.episode_done(), b.episode_done(), 3) == 0);
          const size_t M = in.metric_names.size();
          for (size_t i = 0; i < 3; ++i)
            if (a.episode_done()[i])
              REQUIRE(std::equal(a.episode_metrics() + i * M, a.episode_metrics() + (i + 1) * M, b.episode_metrics() + i * M));
        }
      }

      SECTION("a damaged state is refused by name, or loads into a state that steps safely") {
        // Under the sanitizers (scripts/test --sanitize) an out-of-bounds step fails this section.
        VectorEnv a(s, 2, 8);
        Rng policy(4);
        a.Reset();
        for (int t = 0; t < 37; ++t) {
          for (int i = 0; i < 2; ++i) RandomActions(a, i, policy);
          a.Step();
        }
        const std::vector<uint8_t> good = a.SaveState();
        Rng mut(11);
        int refused = 0, loaded = 0;
        auto attempt = [&](const std::vector<uint8_t>& bytes) {
          VectorEnv b(s, 2, 7);
          b.Reset();
          try {
            b.LoadState(bytes);
          } catch (const RuntimeError& e) {
            ++refused;
            const std::string what = e.what();
            CHECK((what.rfind("environment state", 0) == 0 || what.rfind("not an infobot", 0) == 0 ||
                   what.rfind("grid state", 0) == 0));
            return;
          }
          ++loaded;
          for (int t = 0; t < 30; ++t) {
            for (int i = 0; i < 2; ++i) RandomActions(b, i, policy);
            b.Step();
            for (int k = 0; k < 2 * in.obs_size(); ++k) REQUIRE(std::isfinite(b.obs()[k]));
            for (int k = 0; k < 2 * in.num_agents(); ++k) REQUIRE(std::isfinite(b.reward()[k]));
          }
        };
        const int32_t ints[] = {-1, -2, 1 << 30, 100000000, INT32_MIN, INT32_MAX, 255, 65535};
        const float floats[] = {NAN, INFINITY, -INFINITY, 1e30f, -1e30f, 1e7f};
        for (int m = 0; m < 600; ++m) {
          std::vector<uint8_t> bytes = good;
          const size_t pos = mut.UniformInt(bytes.size());
          switch (m % 4) {
            case 0:  // a random byte flip
              bytes[pos] ^= static_cast<uint8_t>(1 + mut.UniformInt(255));
              break;
            case 1:  // truncated (or one byte too many)
              if (m % 40 == 1) bytes.push_back(0); else bytes.resize(pos);
              break;
            case 2: {  // an out-of-range integer field
              const int32_t v = ints[mut.UniformInt(8)];
              std::memcpy(bytes.data() + std::min(pos, bytes.size() - 4), &v, 4);
              break;
            }
            default: {  // a non-finite or huge float field
              const float v = floats[mut.UniformInt(6)];
              std::memcpy(bytes.data() + std::min(pos, bytes.size() - 4), &v, 4);
            }
          }
          attempt(bytes);
        }
        INFO(refused << " refused, " << loaded << " loaded");
        CHECK(refused > 100);
        CHECK(loaded > 10);  // flips inside the generator state or the buffers' values still load
      }

      SECTION("stepping (auto-resets included) allocates nothing") {
        if (!testing::CountingAvailable()) {
          WARN("allocation counting is off in sanitizer builds");
          return;
        }
        VectorEnv env(s, 4, 1);
        Rng rng(2);
        env.Reset();
        testing::StartCountingAllocations();
        for (int t = 0; t < 500; ++t) {
          for (int i = 0; i < 4; ++i) RandomActions(env, i, rng);
          env.Step();
        }
        CHECK(testing::StopCountingAllocations() == 0);
      }
    }
  }
}
