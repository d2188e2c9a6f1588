// tests/comm/gate_test.cpp — the listener gate: the KL is zero when the policy ignores messages,
// messages at or below tau are dropped (read as zeros) and counted, silent speakers are not
// messages, and a measuring gate withholds nothing.
#include <catch2/catch.hpp>

#include "agents/a2c.h"
#include "agents/ppo.h"
#include "agents/trainer.h"
#include "comm/gate.h"
#include "scenarios/vector_env.h"

using namespace infobot;

namespace {

// A batch of mordatch listener rows with real observations and messages (2 speaker blocks of 21).
struct Rows {
  torch::Tensor obs, goal;
  agents::NetworkShape shape;
};

Rows MordatchRows() {
  auto s = scenarios::MakeScenario("particles/mordatch", Json{{"silence", false}});
  scenarios::VectorEnv env(s, 8, 3);
  agents::EnvTensors io(env);
  env.Reset();
  Rng rng(1);
  for (int i = 0; i < 8 * 3; ++i) {  // everyone speaks something
    env.discrete_actions()[3 * i] = 0;
    env.discrete_actions()[3 * i + 1] = static_cast<int32_t>(rng.UniformInt(20));
    env.discrete_actions()[3 * i + 2] = 0;
  }
  env.Step();
  return {io.Obs(), io.Goal(), io.shape()};
}

}  // namespace

TEST_CASE("gate: a policy that ignores its messages has KL 0 and hears nothing", "[comm]") {
  const Rows r = MordatchRows();
  REQUIRE(r.shape.goal_dim == 40);
  torch::manual_seed(0);
  agents::NetworkOptions net;
  net.bottleneck = "none";  // the actor reads [h, g] directly: zero the weights on g
  agents::Policy policy(r.shape, net);
  {
    torch::NoGradGuard ng;
    for (auto& p : policy->named_parameters()) {
      if (p.key().find("actor.0.weight") != std::string::npos) p.value().narrow(1, r.shape.obs_shape[0], 40).zero_();
    }
  }
  comm::MessageGate gate(2, 0.0);
  const auto out = gate.Apply(*policy, r.obs, r.goal, torch::Tensor());
  CHECK(gate.last_kl().abs().max().item<float>() < 1e-6f);
  CHECK(out.abs().sum().item<float>() == 0.f);  // every message withheld: KL 0 is not > tau 0
  const auto stats = gate.TakeStats();
  CHECK(stats[0] == 0.0);  // comm_rate
  CHECK(stats[1] < 1e-6);  // message_kl
}

TEST_CASE("gate: messages at or below tau are withheld and counted; silence is not a message", "[comm]") {
  Rows r = MordatchRows();
  torch::manual_seed(1);
  agents::NetworkOptions net;
  net.bottleneck = "none";  // the actor reads the messages directly: every message has some effect
  agents::Policy policy(r.shape, net);
  {  // An untrained network barely listens (KL ~1e-7, rounding noise): make the messages matter.
    torch::NoGradGuard ng;
    for (auto& p : policy->named_parameters())
      if (p.key().find("actor.0.weight") != std::string::npos) p.value().narrow(1, r.shape.obs_shape[0], 40).mul_(30.0);
  }
  // Silence speaker block 1 of the first 4 rows.
  r.goal.narrow(0, 0, 4).narrow(1, 20, 20).zero_();
  comm::MessageGate all(2, 0.0);
  auto out = all.Apply(*policy, r.obs, r.goal, torch::Tensor());
  const auto kl = all.last_kl();  // [24, 2]
  REQUIRE(kl.sizes() == torch::IntArrayRef({24, 2}));
  CHECK((kl.narrow(0, 4, 20) > 0).all().item<bool>());  // a random policy listens a little
  CHECK(torch::equal(out, r.goal));                     // tau 0: every message with an effect passes
  auto stats = all.TakeStats();
  CHECK(stats[0] == 1.0);
  // tau at the median KL of the present messages: the ones at or below it are zeroed, the rest kept.
  const auto present = r.goal.view({24, 2, 20}).abs().sum(-1) > 0;
  const double tau = kl.masked_select(present).median().item<double>();
  comm::MessageGate half(2, tau);
  out = half.Apply(*policy, r.obs, r.goal, torch::Tensor()).view({24, 2, 20});
  const auto g = r.goal.view({24, 2, 20});
  int delivered = 0, n_present = 0;
  for (int i = 0; i < 24; ++i)
    for (int k = 0; k < 2; ++k) {
      const bool is_present = present[i][k].item<bool>();
      const bool keep = is_present && kl[i][k].item<double>() > tau;
      n_present += is_present;
      delivered += keep;
      CHECK(torch::equal(out[i][k], keep ? g[i][k] : torch::zeros({20})));
    }
  CHECK(n_present == 44);  // 48 blocks, 4 silent
  stats = half.TakeStats();
  CHECK(stats[0] == Approx(static_cast<double>(delivered) / n_present));
  CHECK(stats[0] < 0.6);
  // A huge tau withholds everything; a measuring gate withholds nothing and reports rate 1.
  comm::MessageGate none(2, 1e9);
  CHECK(none.Apply(*policy, r.obs, r.goal, torch::Tensor()).abs().sum().item<float>() == 0.f);
  comm::MessageGate measure(2, 0.0, /*filter=*/false);
  CHECK(torch::equal(measure.Apply(*policy, r.obs, r.goal, torch::Tensor()), r.goal));
  CHECK(measure.TakeStats()[0] == 1.0);
}

TEST_CASE("gate: A2C trains through it and reports the communication rate", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");
  scenarios::VectorEnv env(s, 4, 2);
  torch::manual_seed(2);
  agents::Policy policy(agents::EnvTensors(env).shape(), agents::NetworkOptions{});
  agents::A2COptions o;
  agents::A2C a2c(env, policy, o);
  a2c.SetGoalFilter(std::make_shared<comm::MessageGate>(1, 0.01));
  agents::UpdateStats st;
  for (int u = 0; u < 20; ++u) st = a2c.Update();
  REQUIRE(st.filter_stats.size() == 2);
  CHECK(st.filter_stats[0].first == "comm_rate");
  CHECK(st.filter_stats[0].second >= 0.0);
  CHECK(st.filter_stats[0].second <= 1.0);
  agents::PPOOptions p;
  agents::PPO ppo(env, policy, p);
  CHECK_THROWS_WITH(ppo.SetGoalFilter(std::make_shared<comm::MessageGate>(1, 0.01)), Catch::Contains("a2c only"));
}

TEST_CASE("gate: the warm-up delivers every message, then tau rises linearly from 0", "[comm]") {
  Rows r = MordatchRows();
  torch::manual_seed(1);
  agents::NetworkOptions net;
  net.bottleneck = "none";
  agents::Policy policy(r.shape, net);
  {
    torch::NoGradGuard ng;
    for (auto& p : policy->named_parameters())
      if (p.key().find("actor.0.weight") != std::string::npos) p.value().narrow(1, r.shape.obs_shape[0], 40).mul_(30.0);
  }
  // Open for 100 steps, then tau rises over 200 steps to 1e9 (which withholds everything).
  comm::MessageGate gate(2, 1e9, /*filter=*/true, 100, 200);
  CHECK(gate.StatNames() == std::vector<std::string>{"comm_rate", "message_kl", "gate_open", "gate_tau"});
  gate.SetStep(99);
  CHECK(gate.Open());
  CHECK(torch::equal(gate.Apply(*policy, r.obs, r.goal, torch::Tensor()), r.goal));  // open: all delivered
  auto st = gate.TakeStats();
  CHECK(st[0] == 1.0);
  CHECK(st[2] == 1.0);
  CHECK(st[3] == 0.0);  // tau has not started rising
  gate.SetStep(100);    // closed, tau 0: every message with an effect passes
  CHECK(!gate.Open());
  CHECK(gate.CurrentTau() == 0.0);
  gate.SetStep(150);
  CHECK(gate.CurrentTau() == Approx(0.25e9));
  gate.SetStep(300);
  CHECK(gate.CurrentTau() == 1e9);
  gate.SetStep(5000);
  CHECK(gate.CurrentTau() == 1e9);
  CHECK(gate.Apply(*policy, r.obs, r.goal, torch::Tensor()).abs().sum().item<float>() == 0.f);
  st = gate.TakeStats();
  CHECK(st[0] == 0.0);
  CHECK(st[2] == 0.0);
  CHECK(st[3] == 1e9);
  // Without a schedule the statistics stay the two they always were.
  CHECK(comm::MessageGate(2, 0.1).StatNames().size() == 2);
}
