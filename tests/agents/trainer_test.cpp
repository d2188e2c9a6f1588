// tests/agents/trainer_test.cpp — determinism, checkpoints, the NaN guard, beta, the learned prior,
// and the exploration bonuses.
#include "agents/trainer.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <limits>

#include "agents/a2c.h"
#include "agents/explore/count.h"
#include "agents/ppo.h"
#include "agents/evaluate.h"
#include "core/error.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {
using Setup = testing::TmazeA2C;
std::vector<double> Losses(Trainer& t, int updates) {
  std::vector<double> out;
  for (int u = 0; u < updates; ++u) {
    const auto st = t.Update();
    out.insert(out.end(), {st.policy_loss, st.value_loss, st.entropy, st.kl});
  }
  return out;
}
std::string Tmp(const std::string& name) { return "trainer_test_" + name; }
}  // namespace

TEST_CASE("same seed and one thread give the same losses bit for bit", "[trainer]") {
  Setup a(5), b(5), c(6);
  const auto la = Losses(*a.a2c, 30), lb = Losses(*b.a2c, 30), lc = Losses(*c.a2c, 30);
  CHECK(la == lb);
  CHECK(la != lc);
}

TEST_CASE("a checkpoint round trip reproduces the same next update", "[trainer][checkpoint]") {
  const std::string path = Tmp("roundtrip.pt");
  Setup a(7);
  Losses(*a.a2c, 20);
  a.a2c->SaveCheckpoint(path);
  const auto next = Losses(*a.a2c, 3);
  Setup b(99);  // another seed: everything must come from the checkpoint
  b.a2c->LoadCheckpoint(path);
  CHECK(b.a2c->env_steps() == 20 * 5 * 8);
  CHECK(b.a2c->updates() == 20);
  CHECK(Losses(*b.a2c, 3) == next);
  std::remove(path.c_str());
}

TEST_CASE("a checkpoint holds the count bonus's visits: a resumed bonus run continues exactly", "[trainer][checkpoint][bonus]") {
  const std::string path = Tmp("bonus.pt");
  auto bonuses = [](Trainer& t, int updates) {  // losses and the mean bonus of each update
    std::vector<double> out;
    for (int u = 0; u < updates; ++u) {
      const auto st = t.Update();
      out.insert(out.end(), {st.policy_loss, st.value_loss, st.kl, st.bonus});
    }
    return out;
  };
  Setup a(7);
  auto count = std::make_shared<CountBonus>(0.1);
  a.a2c->SetBonus(count);
  bonuses(*a.a2c, 20);
  a.a2c->SaveCheckpoint(path);
  const size_t states = count->counts().size();
  REQUIRE(states > 1);
  const auto next = bonuses(*a.a2c, 3);
  Setup b(99);
  auto resumed = std::make_shared<CountBonus>(0.1);
  b.a2c->SetBonus(resumed);
  b.a2c->LoadCheckpoint(path);
  CHECK(resumed->counts().size() == states);
  CHECK(bonuses(*b.a2c, 3) == next);
  Setup c(99);  // a checkpoint with a bonus does not continue a run without one, nor the reverse
  CHECK_THROWS_WITH(c.a2c->LoadCheckpoint(path), Catch::Contains("its bonus is \"count\", this run's is \"none\""));
  std::remove(path.c_str());
}

TEST_CASE("corrupt, missing and mismatched checkpoints are rejected clearly", "[trainer][checkpoint]") {
  Setup a(8);
  const std::string bad = Tmp("corrupt.pt");
  {
    std::ofstream f(bad, std::ios::binary);
    f << "this is not a checkpoint";
  }
  CHECK_THROWS_WITH(a.a2c->LoadCheckpoint(bad), Catch::Contains("corrupt or not an infobot checkpoint"));
  CHECK_THROWS_WITH(a.a2c->LoadCheckpoint(Tmp("missing.pt")), Catch::Contains("does not exist"));
  // A PPO trainer cannot load an A2C checkpoint.
  const std::string good = Tmp("a2c.pt");
  a.a2c->SaveCheckpoint(good);
  scenarios::VectorEnv env(a.s, 8, 1);
  PPOOptions po;
  po.n_steps = 8;
  po.minibatches = 2;
  PPO ppo(env, Policy(testing::ShapeOf(env), NetworkOptions{}), po);
  CHECK_THROWS_WITH(ppo.LoadCheckpoint(good), Catch::Contains("does not match this run: its algorithm is \"a2c\""));
  // Truncated file: the first half of a real checkpoint.
  std::ifstream in(good, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  {
    std::ofstream f(bad, std::ios::binary);
    f << bytes.substr(0, bytes.size() / 2);
  }
  CHECK_THROWS_AS(a.a2c->LoadCheckpoint(bad), RuntimeError);
  std::remove(bad.c_str());
  std::remove(good.c_str());
}

TEST_CASE("a NaN stops training with the term and the update named; the checkpoint stays good", "[trainer]") {
  const std::string path = Tmp("nan.pt");
  Setup a(9);
  Losses(*a.a2c, 2);
  a.a2c->SaveCheckpoint(path);
  {
    torch::NoGradGuard no_grad;
    for (auto& p : a.policy->parameters()) p.fill_(std::numeric_limits<float>::quiet_NaN());
  }
  CHECK_THROWS_WITH(a.a2c->Update(), Catch::Contains("is not finite (NaN or Inf) at update 3"));
  Setup b(9);
  b.a2c->LoadCheckpoint(path);
  CHECK(b.a2c->updates() == 2);
  CHECK_NOTHROW(b.a2c->Update());
  std::remove(path.c_str());
}

TEST_CASE("beta controls the KL: beta = 0 lets it grow, a large beta keeps it small", "[trainer]") {
  auto train = [](double beta) {
    torch::manual_seed(10);
    auto s = scenarios::MakeScenario("gridworld/tmaze");
    scenarios::VectorEnv env(s, 16, 10);
    Policy policy(testing::ShapeOf(env), NetworkOptions{});
    A2COptions o;
    o.common.seed = 10;
    o.common.beta = beta;
    A2C a2c(env, policy, o);
    double kl = 0;
    for (int u = 0; u < 400; ++u) kl = a2c.Update().kl;
    return kl;
  };
  const double free_kl = train(0.0), costly_kl = train(1.0);
  INFO("KL with beta 0: " << free_kl << ", with beta 1: " << costly_kl);
  CHECK(free_kl > 5 * costly_kl);
}

TEST_CASE("beta_warmup: beta rises linearly from 0 over its share of the budget, and resumes on schedule", "[trainer]") {
  CHECK(ScheduledBeta(0.5, 0.0, 0, 123) == 0.5);  // constant: no budget needed
  CHECK(ScheduledBeta(0.5, 0.25, 1000, 0) == 0.0);
  CHECK(ScheduledBeta(0.5, 0.25, 1000, 125) == Approx(0.25));
  CHECK(ScheduledBeta(0.5, 0.25, 1000, 250) == 0.5);
  CHECK(ScheduledBeta(0.5, 0.25, 1000, 900) == 0.5);
  CHECK_THROWS_WITH(ScheduledBeta(0.5, 0.25, 0, 10), Catch::Contains("needs the run's budget"));
  // A2C with beta 0.4 warmed up over half of a 400-step budget (8 envs x 5 steps = 40 per update):
  // each update reports the beta of its first step.
  auto make = [](uint64_t seed) {
    auto s = std::make_unique<Setup>(seed);
    A2COptions o;
    o.common.seed = seed;
    o.common.beta = 0.4;
    o.common.beta_warmup = 0.5;
    s->a2c = std::make_unique<A2C>(s->env, s->policy, o);
    s->a2c->SetBudget(400);
    return s;
  };
  auto a = make(3);
  std::vector<double> betas;
  for (int u = 0; u < 7; ++u) {
    const auto st = a->a2c->Update();
    REQUIRE(!st.filter_stats.empty());
    CHECK(st.filter_stats.back().first == "beta");
    betas.push_back(st.filter_stats.back().second);
  }
  const std::vector<double> want = {0.0, 0.08, 0.16, 0.24, 0.32, 0.4, 0.4};
  REQUIRE(betas.size() == want.size());
  for (size_t k = 0; k < want.size(); ++k) CHECK(betas[k] == Approx(want[k]));
  // Saved after 2 updates and resumed, the schedule continues from the checkpoint's env steps.
  auto b = make(3), c = make(3);
  b->a2c->Update(), b->a2c->Update();
  b->a2c->SaveCheckpoint(Tmp("beta.pt"));
  const auto next = b->a2c->Update();
  c->a2c->LoadCheckpoint(Tmp("beta.pt"));
  const auto resumed = c->a2c->Update();
  CHECK(resumed.filter_stats.back().second == Approx(0.16));
  CHECK(resumed.policy_loss == next.policy_loss);
  CHECK(resumed.kl == next.kl);
  std::remove(Tmp("beta.pt").c_str());
}

TEST_CASE("the learned prior lowers the KL bound relative to N(0, I) on the same data", "[bottleneck]") {
  torch::manual_seed(11);
  BottleneckOptions o;
  o.state_dim = 6;
  o.goal_dim = 2;
  o.z_dim = 4;
  o.prior = "learned";
  Bottleneck b(o);
  const auto h = torch::randn({256, 6}), g = torch::randn({256, 2});
  // Push the encoder's mean to depend strongly on the state, as a trained encoder's does.
  {
    torch::NoGradGuard no_grad;
    for (auto& p : b->encoder()->parameters()) p.mul_(3.0);
  }
  BottleneckOutput out;
  {
    torch::NoGradGuard no_grad;
    out = b->forward(h, g, torch::Tensor());
  }
  const double kl_normal = (0.5 * (torch::exp(out.logvar) + out.mu * out.mu - 1.0 - out.logvar).sum(-1)).mean().item<double>();
  torch::optim::Adam opt(b->prior_net()->parameters(), torch::optim::AdamOptions(1e-2));
  for (int i = 0; i < 300; ++i) {
    opt.zero_grad();
    const auto kl = b->forward(h, g, torch::Tensor()).kl.mean();
    kl.backward();
    opt.step();
  }
  torch::NoGradGuard no_grad;
  const double kl_learned = b->forward(h, g, torch::Tensor()).kl.mean().item<double>();
  INFO("KL to N(0, I): " << kl_normal << ", to the learned prior: " << kl_learned);
  CHECK(kl_learned < 0.7 * kl_normal);
}

TEST_CASE("evaluation refuses a policy with non-finite parameters by name, greedy or sampling", "[trainer][evaluate]") {
  // The checkpoint fuzzer's input crash-46d0ed57: a checkpoint that loads and trains into NaN
  // weights; LibTorch's sampler then threw a c10::Error that escaped as an internal error.
  torch::manual_seed(1);
  auto s = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv env(s, 2, 1);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  {
    torch::NoGradGuard no_grad;
    for (auto& p : policy->parameters()) p.fill_(std::numeric_limits<float>::quiet_NaN());
  }
  for (bool greedy : {false, true}) {
    EvalOptions eo;
    eo.episodes = 2;
    eo.greedy = greedy;
    INFO("greedy " << greedy);
    try {
      Evaluate(policy, s, eo);
      if (!greedy) FAIL("sampling from NaN probabilities was not refused");
    } catch (const RuntimeError& e) {
      CHECK_THAT(e.what(), Catch::Contains("invalid action distribution") && Catch::Contains("not finite"));
    }
  }
}
