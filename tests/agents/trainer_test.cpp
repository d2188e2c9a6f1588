// tests/agents/trainer_test.cpp — determinism, checkpoints, the NaN guard, beta, the learned prior,
// and the exploration bonuses.
#include "agents/trainer.h"

#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>

#include "agents/a2c.h"
#include "agents/explore/count.h"
#include "agents/explore/infobot.h"
#include "agents/ppo.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {
struct Setup {
  explicit Setup(uint64_t seed, int envs = 8) : s(scenarios::MakeScenario("gridworld/tmaze")), env(s, envs, seed) {
    torch::manual_seed(seed);
    policy = Policy(testing::ShapeOf(env), NetworkOptions{});
    A2COptions o;
    o.common.seed = seed;
    a2c = std::make_unique<A2C>(env, policy, o);
  }
  scenarios::ScenarioPtr s;
  scenarios::VectorEnv env;
  Policy policy{nullptr};
  std::unique_ptr<A2C> a2c;
};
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

TEST_CASE("count bonus: beta / sqrt(c), c starting at 1 and counting each visit", "[bonus]") {
  CountBonus bonus(0.5);
  const auto a = torch::tensor({{1.f, 0.f}}), b = torch::tensor({{0.f, 1.f}});
  const auto g = torch::zeros({1, 0});
  CHECK(bonus.Reward(a, g).item<float>() == Approx(0.5));
  CHECK(bonus.Reward(a, g).item<float>() == Approx(0.5 / std::sqrt(2.0)));
  CHECK(bonus.Reward(b, g).item<float>() == Approx(0.5));
  CHECK(bonus.Reward(a, g).item<float>() == Approx(0.5 / std::sqrt(3.0)));
}

TEST_CASE("InfoBot bonus: a frozen encoder from a checkpoint, KL / sqrt(c)", "[bonus][checkpoint]") {
  const std::string path = Tmp("encoder.pt");
  Setup a(12);
  Losses(*a.a2c, 5);
  a.a2c->SaveCheckpoint(path);
  auto bonus = InfoBotBonus::FromCheckpoint(path, testing::ShapeOf(a.env), 2.0);
  agents::EnvTensors io(a.env);
  const auto obs = io.Obs().slice(0, 0, 1), goal = io.Goal().slice(0, 0, 1);
  torch::NoGradGuard no_grad;
  const double kl = a.policy->forward(obs, goal, torch::Tensor(), torch::Tensor()).kl.item<double>();
  CHECK(bonus->Reward(obs, goal).item<double>() == Approx(2.0 * kl));
  CHECK(bonus->Reward(obs, goal).item<double>() == Approx(2.0 * kl / std::sqrt(2.0)));
  NetworkShape other = testing::ShapeOf(a.env);
  other.goal_dim = 3;
  CHECK_THROWS_WITH(InfoBotBonus::FromCheckpoint(path, other, 1.0), Catch::Contains("was trained on observations/goals"));
  std::remove(path.c_str());
}

TEST_CASE("positive signalling: the utterance information is H(mean p) - mean H(p)", "[trainer][comm]") {
  auto s = scenarios::MakeScenario("particles/reference");
  scenarios::VectorEnv env(s, 2, 0);
  torch::manual_seed(0);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2COptions o;
  A2C a2c(env, policy, o);
  a2c.SetSignalling(0.1);
  const int V = static_cast<int>(s->info().agents[0].discrete_actions.nvec()[1]);  // [move, utterance]
  auto dist = [&](const torch::Tensor& utter_logits) {
    const int64_t n = utter_logits.size(0);
    return ActionDistribution({5, V}, torch::cat({torch::zeros({n, 5}), utter_logits}, 1), torch::Tensor(),
                              torch::Tensor());
  };
  // Every row the same distribution: no information, whatever its entropy.
  CHECK(a2c.UtteranceInformation(dist(torch::randn({1, V}).repeat({6, 1}))).item<double>() == Approx(0).margin(1e-5));
  // Three rows each certain of a different symbol: log 3 nats.
  auto certain = torch::full({3, V}, -30.f);
  for (int r = 0; r < 3; ++r) certain[r][r] = 30.f;
  CHECK(a2c.UtteranceInformation(dist(certain)).item<double>() == Approx(std::log(3.0)).margin(1e-4));
  // A run step with signalling reports the statistic.
  const auto st = a2c.Update();
  bool found = false;
  for (const auto& [name, v] : st.filter_stats) found |= name == "utterance_info" && std::isfinite(v) && v >= -1e-6;
  CHECK(found);
}

TEST_CASE("differentiable messages: straight-through values, gradients into the speaker's step before", "[trainer][comm]") {
  auto s = scenarios::MakeScenario("particles/reference");  // 2 agents, vocab 10, messages on the goal channel
  scenarios::VectorEnv env(s, 1, 0);
  torch::manual_seed(0);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2C a2c(env, policy, A2COptions{});
  a2c.SetDifferentiableMessages(true);
  const int V = 10, T = 3, N = 2;  // one instance, rows = its two agents
  // Agent 0 says 3 at t = 0 and agent 1 says 7; at t = 1 each hears the other's symbol; at t = 2
  // agent 0's message did not arrive (withheld or a new episode).
  auto said = torch::tensor({{3, 7}, {1, 2}, {4, 5}}, torch::kInt64);
  auto goal = torch::zeros({T, N, V});
  goal[1][1][3] = 1;  // listener 1 hears speaker 0's symbol of t = 0
  goal[1][0][7] = 1;  // listener 0 hears speaker 1's symbol of t = 0
  goal[2][0][2] = 1;  // listener 0 hears speaker 1's symbol of t = 1; listener 1 hears nothing
  auto probs = torch::softmax(torch::randn({T, N, V}), -1).requires_grad_(true);
  const auto out = a2c.StraightThrough(goal, probs, said);
  CHECK(torch::allclose(out, goal));  // the listeners read exactly what was delivered
  // The gradient of listener 1's block at t = 1 reaches speaker 0's probabilities at t = 0, and
  // no delivered-nothing block passes any.
  out[1][1].sum().backward({}, /*retain_graph=*/true);
  CHECK(probs.grad()[0][0].abs().sum().item<float>() > 0.5f);
  CHECK(probs.grad()[0][1].abs().sum().item<float>() == 0.f);
  CHECK(probs.grad()[1].abs().sum().item<float>() == 0.f);
  probs.grad().zero_();
  out[2][1].sum().backward();  // listener 1 at t = 2 heard nothing
  CHECK(probs.grad().abs().sum().item<float>() == 0.f);
  // A scenario without message blocks on the goal channel is refused by name.
  auto t = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv tenv(t, 1, 0);
  Policy tp(testing::ShapeOf(tenv), NetworkOptions{});
  A2C ta(tenv, tp, A2COptions{});
  CHECK_THROWS_WITH(ta.SetDifferentiableMessages(true), Catch::Contains("/agent/comm/differentiable"));
}

TEST_CASE("goal prediction: cross-entropy over delivered blocks, gradients into the speakers", "[trainer][comm]") {
  auto s = scenarios::MakeScenario("particles/reference");  // labels: the target the other must reach (3 values)
  scenarios::VectorEnv env(s, 1, 0);
  torch::manual_seed(0);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2C a2c(env, policy, A2COptions{});
  const int64_t before = static_cast<int64_t>(policy->parameters().size());
  a2c.SetGoalPrediction(1.0);
  REQUIRE(a2c.predicts_goal());
  CHECK(static_cast<int64_t>(policy->parameters().size()) == before + 2);  // the head's weight and bias
  const int V = 10, T = 2, N = 2;
  auto said = torch::tensor({{3, 7}, {1, 2}}, torch::kInt64);
  auto goal = torch::zeros({T, N, V});
  goal[1][1][3] = 1;  // listener 1 hears speaker 0's symbol 3; listener 0 hears nothing at t = 1
  goal[0][0][5] = 1;  // at t = 0 listener 0 hears symbol 5 (spoken before this rollout: no gradient path)
  // Labels per row at t: speaker 0's label is 2, speaker 1's is 0 (row 1's label at t = 0 is undefined).
  auto labels = torch::tensor({{{2}, {-1}}, {{2}, {0}}}, torch::kInt64);
  auto probs = torch::softmax(torch::randn({T, N, V}), -1).requires_grad_(true);
  const auto st = a2c.StraightThrough(goal, probs, said);
  double accuracy = -1;
  const auto loss = a2c.GoalPredictionLoss(st, labels, &accuracy);
  // Only one block counts: listener 1's at t = 1 (speaker 0, label 2). Listener 0's block at t = 0
  // holds a symbol but its speaker's label is -1; the other blocks are empty.
  auto head = policy->named_children();
  torch::nn::Linear lin{nullptr};
  for (const auto& c : head)
    if (c.key() == "goal_predictor") lin = torch::nn::Linear(std::dynamic_pointer_cast<torch::nn::LinearImpl>(c.value()));
  REQUIRE(!lin.is_empty());
  const auto logits = lin->forward(goal[1][1]);
  const double want = -torch::log_softmax(logits, -1)[2].item<double>();
  CHECK(loss.item<double>() == Approx(want).epsilon(1e-5));
  CHECK(accuracy == (logits.argmax().item<int64_t>() == 2 ? 1.0 : 0.0));
  // The loss reaches speaker 0's utterance probabilities at t = 0 only.
  loss.backward();
  CHECK(probs.grad()[0][0].abs().sum().item<float>() > 0.f);
  CHECK(probs.grad()[0][1].abs().sum().item<float>() == 0.f);
  CHECK(probs.grad()[1].abs().sum().item<float>() == 0.f);
  // An update reports the head's loss and accuracy.
  const auto stats = a2c.Update();
  int found = 0;
  for (const auto& [name, v] : stats.filter_stats) found += (name == "goal_prediction" || name == "goal_accuracy") && std::isfinite(v);
  CHECK(found == 2);
  // The head is saved with the checkpoint; a run without it refuses that checkpoint, by name.
  const std::string path = Tmp("predictor.pt");
  a2c.SaveCheckpoint(path);
  {
    scenarios::VectorEnv env2(s, 1, 0);
    Policy p2(testing::ShapeOf(env2), NetworkOptions{});
    A2C b(env2, p2, A2COptions{});
    CHECK_THROWS_WITH(b.LoadCheckpoint(path), Catch::Contains("goal_predictor"));
    scenarios::VectorEnv env3(s, 1, 0);
    Policy p3(testing::ShapeOf(env3), NetworkOptions{});
    A2C c(env3, p3, A2COptions{});
    c.SetGoalPrediction(1.0);
    c.LoadCheckpoint(path);
    CHECK(c.Update().policy_loss == a2c.Update().policy_loss);  // the same next update
  }
  std::remove(path.c_str());
  // A scenario without labels is refused by name.
  auto t = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv tenv(t, 1, 0);
  Policy tp(testing::ShapeOf(tenv), NetworkOptions{});
  A2C ta(tenv, tp, A2COptions{});
  CHECK_THROWS_WITH(ta.SetGoalPrediction(1.0), Catch::Contains("/agent/comm/predict_goal"));
}
