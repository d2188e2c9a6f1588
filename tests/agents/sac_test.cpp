// tests/agents/sac_test.cpp — SAC (agents/sac.h): the squashed log-probability, the critic target
// and losses against hand computations, the Polyak target update, the temperature's direction,
// the replay buffer's ring and flags, learning the point mass, checkpoints.
#include "agents/sac.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "fuzz/archive_tree.h"
#include "scenarios/vector_env.h"

using namespace infobot;
using namespace infobot::agents;

namespace {

NetworkOptions Tiny(const std::string& bottleneck = "none") {
  NetworkOptions n;
  n.actor_hidden = {5};
  n.critic_hidden = {4, 3};
  n.bottleneck = bottleneck;
  n.z_dim = 2;
  n.encoder_hidden = {};
  return n;
}

SACOptions Small(uint64_t seed = 3) {
  SACOptions o;
  o.seed = seed;
  o.learning_starts = 20;
  o.batch_size = 8;
  o.buffer_size = 1000;
  return o;
}

// y = W x + b, relu unless last, for one row, from a Linear's parameters (by hand, in double).
std::vector<double> Dense(const torch::Tensor& w, const torch::Tensor& b, const std::vector<double>& x, bool relu) {
  std::vector<double> y(static_cast<size_t>(w.size(0)));
  for (int64_t i = 0; i < w.size(0); ++i) {
    double s = b[i].item<double>();
    for (int64_t j = 0; j < w.size(1); ++j) s += w[i][j].item<double>() * x[static_cast<size_t>(j)];
    y[static_cast<size_t>(i)] = relu ? std::max(0.0, s) : s;
  }
  return y;
}

// Q_k(x) by hand from the twin module's stacked weights [2, in, out].
double HandQ(const TwinQ& q, int k, std::vector<double> x) {
  const auto params = q->named_parameters();
  const int layers = static_cast<int>(params.size() / 2);
  for (int l = 0; l < layers; ++l) {
    const auto w = params["w" + std::to_string(l)][k].t();  // [out, in]
    const auto b = params["b" + std::to_string(l)][k][0];
    x = Dense(w, b, x, l + 1 < layers);
  }
  return x[0];
}

std::vector<double> Row(const torch::Tensor& t, int64_t r) {
  std::vector<double> v;
  for (int64_t j = 0; j < t.size(1); ++j) v.push_back(t[r][j].item<double>());
  return v;
}

}  // namespace

TEST_CASE("sac actor: the squashed Gaussian's log-probability matches a hand computation", "[sac]") {
  torch::manual_seed(5);
  const float low = -2.f, high = 1.f;  // scale 1.5, bias -0.5
  SACActor actor(3, 0, 2, low, high, Tiny());
  const auto obs = torch::tensor({{0.3f, -0.7f, 1.1f}, {-1.f, 0.2f, 0.f}});
  const auto eps = torch::tensor({{0.5f, -1.2f}, {2.f, 0.1f}});
  const auto out = actor->forward(obs, torch::zeros({2, 0}), torch::Tensor(), eps);
  const auto p = actor->named_parameters();
  for (int64_t r = 0; r < 2; ++r) {
    const auto h = Dense(p["trunk.0.weight"], p["trunk.0.bias"], Row(obs, r), true);
    const auto mean = Dense(p["mean.weight"], p["mean.bias"], h, false);
    const auto raw = Dense(p["log_std.weight"], p["log_std.bias"], h, false);
    double logp = 0;
    for (int i = 0; i < 2; ++i) {
      const double log_std = -5.0 + 3.5 * (std::tanh(raw[i]) + 1.0);
      const double sd = std::exp(log_std), e = eps[r][i].item<double>();
      const double u = mean[i] + sd * e;
      const double z = (u - mean[i]) / sd;  // the Normal's log density written out, not from eps
      logp += -0.5 * z * z - std::log(sd) - 0.5 * std::log(2 * M_PI) - std::log(1.5 * (1 - std::tanh(u) * std::tanh(u)) + 1e-6);
      CHECK(out.action[r][i].item<double>() == Approx(1.5 * std::tanh(u) - 0.5).margin(1e-6));
    }
    CHECK(out.log_prob[r].item<double>() == Approx(logp).margin(1e-4));
  }
  // Without action noise: the deterministic action tanh(mean), inside the bounds.
  const auto mode = actor->forward(obs, torch::zeros({2, 0}), torch::Tensor(), torch::Tensor());
  CHECK(!mode.log_prob.defined());
  CHECK(mode.action.min().item<float>() >= low);
  CHECK(mode.action.max().item<float>() <= high);
}

TEST_CASE("sac: the critic target and loss match hand computations; terminated rows do not bootstrap", "[sac]") {
  auto s = scenarios::MakeScenario("control/point_mass");
  scenarios::VectorEnv env(s, 1, 3);
  SAC sac(env, Tiny(), Small());
  ReplayBatch b;
  b.obs = torch::randn({3, 6});
  b.goal = torch::zeros({3, 0});
  b.action = torch::rand({3, 2}) * 2 - 1;
  b.reward = torch::tensor({0.5f, -1.f, 2.f});
  b.next_obs = torch::randn({3, 6});
  b.terminated = torch::tensor({0.f, 1.f, 0.f});
  b.truncated = torch::tensor({0.f, 0.f, 1.f});  // a time-limit end: bootstraps
  const auto eps = torch::randn({3, 2});
  const auto y = sac.CriticTarget(b, torch::Tensor(), eps);
  const auto next = sac.actor()->forward(b.next_obs, b.goal, torch::Tensor(), eps);
  const double gamma = 0.99, alpha = sac.alpha();
  CHECK(alpha == 1.0);  // autotune starts at alpha = 1
  double loss = 0;
  for (int64_t r = 0; r < 3; ++r) {
    std::vector<double> x = Row(b.next_obs, r), a = Row(next.action, r);
    x.insert(x.end(), a.begin(), a.end());
    const double soft = std::min(HandQ(sac.target(), 0, x), HandQ(sac.target(), 1, x)) - alpha * next.log_prob[r].item<double>();
    const double want = b.reward[r].item<double>() + gamma * (1 - b.terminated[r].item<double>()) * soft;
    CHECK(y[r].item<double>() == Approx(want).margin(1e-5));
    std::vector<double> xo = Row(b.obs, r), ao = Row(b.action, r);
    xo.insert(xo.end(), ao.begin(), ao.end());
    for (int k = 0; k < 2; ++k) loss += std::pow(HandQ(sac.critic(), k, xo) - want, 2) / 3.0;
  }
  CHECK(y[1].item<double>() == Approx(-1.0).margin(1e-6));  // terminated: the reward alone
  CHECK(sac.CriticLoss(b, y).item<double>() == Approx(loss).epsilon(1e-5));
  // The actor's loss: mean(alpha log pi - min Q) at its own sample.
  torch::Tensor logp, kl;
  const auto actor_loss = sac.ActorLoss(b, torch::Tensor(), eps, &logp, &kl);
  const auto pi = sac.actor()->forward(b.obs, b.goal, torch::Tensor(), eps);
  double want_actor = 0;
  for (int64_t r = 0; r < 3; ++r) {
    std::vector<double> x = Row(b.obs, r), a = Row(pi.action.detach(), r);
    x.insert(x.end(), a.begin(), a.end());
    want_actor += (alpha * pi.log_prob[r].item<double>() - std::min(HandQ(sac.critic(), 0, x), HandQ(sac.critic(), 1, x))) / 3;
  }
  CHECK(actor_loss.item<double>() == Approx(want_actor).margin(1e-5));
  CHECK(kl.abs().sum().item<double>() == 0.0);  // no bottleneck
}

TEST_CASE("sac: the InfoBot form subtracts beta KL from the reward and adds it to the actor's loss", "[sac]") {
  auto s = scenarios::MakeScenario("control/point_mass");
  scenarios::VectorEnv env(s, 1, 3);
  SACOptions o = Small();
  o.beta = 0.5;
  SAC with(env, Tiny("kl"), o);
  ReplayBatch b;
  b.obs = torch::randn({4, 6});
  b.goal = torch::zeros({4, 0});
  b.action = torch::zeros({4, 2});
  b.reward = torch::zeros({4});
  b.next_obs = b.obs.clone();
  b.terminated = torch::ones({4});  // no bootstrap: y is the modified reward alone
  b.truncated = torch::zeros({4});
  const auto y = with.CriticTarget(b, torch::randn({4, 2}), torch::randn({4, 2}));
  const auto kl = with.actor()->KL(b.obs, b.goal).detach();
  CHECK(kl.min().item<float>() > 0);
  CHECK(torch::allclose(y, -0.5 * kl, 1e-5, 1e-6));
}

TEST_CASE("sac: targets follow the critics by Polyak averaging, and the temperature moves toward its target", "[sac]") {
  auto s = scenarios::MakeScenario("control/point_mass");
  scenarios::VectorEnv env(s, 1, 4);
  SACOptions o = Small(4);
  o.tau = 0.1;
  SAC sac(env, Tiny(), o);
  while (sac.gradient_steps() == 0) sac.Update();  // learning_starts random steps, then the first step
  auto flat = [](const TwinQ& q) {
    std::vector<torch::Tensor> v;
    for (const auto& p : q->parameters()) v.push_back(p.detach().reshape({-1}));
    return torch::cat(v);
  };
  const auto t0 = flat(sac.target());
  UpdateStats st;
  sac.GradientStep(&st);
  const auto c1 = flat(sac.critic()), t1 = flat(sac.target());
  CHECK(torch::allclose(t1, 0.9 * t0 + 0.1 * c1, 1e-5, 1e-6));
  CHECK(!torch::allclose(t1, t0));

  // The temperature's loss pushes log alpha up while the entropy is below the target -|A| (log pi
  // above |A|), down while it is above.
  for (float logp : {5.f, -5.f}) {
    sac.log_alpha().mutable_grad() = torch::Tensor();
    sac.AlphaLoss(torch::full({8}, logp)).backward();
    const float g = sac.log_alpha().grad().item<float>();  // d loss / d log alpha = -(log pi - |A|)
    CHECK(g == Approx(-(logp + sac.target_entropy())));
    CHECK((logp + sac.target_entropy() > 0 ? g < 0 : g > 0));
  }
}

TEST_CASE("replay buffer: the ring overwrites the oldest rows, samples the filled part, keeps both end flags", "[sac][replay]") {
  ReplayBuffer r(3, 1, 0, 1);
  auto add = [&](float v, float term, float trunc) {
    r.Add(torch::full({1, 1}, v), torch::zeros({1, 0}), torch::full({1, 1}, -v), torch::full({1}, 10 * v),
          torch::full({1, 1}, v + 0.5f), torch::full({1}, term), torch::full({1}, trunc));
  };
  add(1, 0, 0);
  add(2, 1, 0);
  CHECK(r.size() == 2);
  at::Generator gen = at::detail::createCPUGenerator(1);
  const auto s = r.Sample(200, gen);
  CHECK(s.obs.min().item<float>() == 1.f);
  CHECK(s.obs.max().item<float>() == 2.f);  // never an unwritten row
  add(3, 0, 1);
  add(4, 0, 0);  // overwrites row 0 (value 1)
  CHECK(r.size() == 3);
  CHECK(r.next() == 1);
  const auto all = r.Gather(torch::tensor({0, 1, 2}, torch::kLong));
  CHECK(all.obs.view({-1}).equal(torch::tensor({4.f, 2.f, 3.f})));
  CHECK(all.action.view({-1}).equal(torch::tensor({-4.f, -2.f, -3.f})));
  CHECK(all.reward.equal(torch::tensor({40.f, 20.f, 30.f})));
  CHECK(all.next_obs.view({-1}).equal(torch::tensor({4.5f, 2.5f, 3.5f})));
  CHECK(all.terminated.equal(torch::tensor({0.f, 1.f, 0.f})));
  CHECK(all.truncated.equal(torch::tensor({0.f, 0.f, 1.f})));
  // Loading refuses flags that are not 0/1 and positions outside the rows.
  auto bad = r.Filled().clone();
  bad[0][r.stride() - 1] = 0.5f;
  CHECK_THROWS_WITH(r.Load(bad, 1, "checkpoint x"), Catch::Contains("flags other than 0 and 1"));
  CHECK_THROWS_WITH(r.Load(r.Filled().slice(0, 0, 2).clone(), 0, "checkpoint x"), Catch::Contains("position"));
}

TEST_CASE("sac learns the point mass within a seeded small budget", "[sac][learning]") {
  auto s = scenarios::MakeScenario("control/point_mass");
  scenarios::VectorEnv env(s, 1, 7);
  NetworkOptions net;
  net.actor_hidden = {64, 64};
  net.critic_hidden = {64, 64};
  net.bottleneck = "none";
  SACOptions o;
  o.seed = 7;
  o.learning_starts = 500;
  SAC sac(env, net, o);
  EvalOptions eo;
  eo.episodes = 20;
  eo.seed = 9;
  const double before = sac.Evaluate(s, eo).metrics[0].second;
  while (sac.env_steps() < 6000) sac.Update();
  const auto after = sac.Evaluate(s, eo);
  INFO("success before " << before << ", after " << after.metrics[0].second << ", final distance "
                         << after.metrics[1].second);
  CHECK(after.metrics[0].second >= 0.8);
  CHECK(after.metrics[1].second < 0.1);
}

TEST_CASE("sac: a checkpoint continues the same next updates, with or without a saved replay buffer", "[sac][checkpoint]") {
  auto s = scenarios::MakeScenario("control/point_mass");
  for (bool save_replay : {true, false}) {
    scenarios::VectorEnv env_a(s, 2, 5), env_b(s, 2, 77);
    SACOptions o = Small(5);
    o.save_replay = save_replay;
    SAC a(env_a, Tiny("kl"), o);
    for (int u = 0; u < 30; ++u) a.Update();
    a.SaveCheckpoint("sac_test.pt");
    std::vector<double> next;
    for (int u = 0; u < 5; ++u) {
      const auto st = a.Update();
      next.insert(next.end(), {st.value_loss, st.policy_loss, a.alpha()});
    }
    SACOptions ob = o;
    ob.seed = 77;  // everything must come from the file
    SAC b(env_b, Tiny("kl"), ob);
    b.LoadCheckpoint("sac_test.pt");
    CHECK(b.env_steps() == 60);
    CHECK(b.replay().size() == (save_replay ? 60 : 0));
    std::vector<double> got;
    for (int u = 0; u < 5; ++u) {
      const auto st = b.Update();
      got.insert(got.end(), {st.value_loss, st.policy_loss, b.alpha()});
    }
    if (save_replay) {
      CHECK(got == next);
    } else {
      CHECK(b.gradient_steps() == a.gradient_steps() - 10);  // waits for learning_starts fresh transitions
    }
    // A flag of the wrong type is named (the checkpoint fuzzer found it).
    auto tree = fuzz::ReadTreeFile("sac_test.pt");
    fuzz::Node* meta = fuzz::FindNode(tree, {"metadata"});
    REQUIRE(meta != nullptr);
    Json m = Json::parse(meta->value.toStringRef());
    m["replay"] = 1;
    meta->value = c10::IValue(m.dump());
    std::ofstream("sac_test_typed.pt", std::ios::binary) << fuzz::TreeBytes(tree);
    SAC c(env_b, Tiny("kl"), ob);
    CHECK_THROWS_WITH(c.LoadCheckpoint("sac_test_typed.pt"),
                      Catch::Contains("has malformed metadata: its replay is 1, expected true or false"));
    std::remove("sac_test_typed.pt");
    std::remove("sac_test.pt");
  }
}
