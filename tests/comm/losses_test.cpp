// tests/comm/losses_test.cpp — the communication losses (comm/losses.h): positive signalling's
// information estimate, the straight-through channel's values and gradient paths, goal
// prediction's cross-entropy and its head in checkpoints, the action-level KL cost's value and
// gradient path and its place in A2C's reward and loss.
#include "comm/losses.h"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>

#include "agents/a2c.h"
#include "comm/gate.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;
using infobot::comm::CommLosses;

namespace {
CommOptions Signal(double coef) {
  CommOptions o;
  o.signal_coef = coef;
  return o;
}
CommOptions Differentiable() {
  CommOptions o;
  o.differentiable = true;
  return o;
}
CommOptions ActionCost() {
  CommOptions o;
  o.kl_cost = "action";
  return o;
}
CommOptions Predict(double coef) {
  CommOptions o;
  o.predict_goal = coef;
  return o;
}
// The losses `options` asks for, attached to the trainer as the runner attaches them.
std::shared_ptr<CommLosses> Attach(Trainer& trainer, const CommOptions& options) {
  auto losses = CommLosses::Make(trainer, options);
  trainer.SetExtension(losses);
  return losses;
}
std::string Tmp(const std::string& name) { return "losses_test_" + name; }
}  // namespace

TEST_CASE("positive signalling: the utterance information is H(mean p) - mean H(p)", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");
  scenarios::VectorEnv env(s, 2, 0);
  torch::manual_seed(0);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2COptions o;
  A2C a2c(env, policy, o);
  const auto losses = Attach(a2c, Signal(0.1));
  const int V = static_cast<int>(s->info().agents[0].discrete_actions.nvec()[1]);  // [move, utterance]
  auto dist = [&](const torch::Tensor& utter_logits) {
    const int64_t n = utter_logits.size(0);
    return ActionDistribution({5, V}, torch::cat({torch::zeros({n, 5}), utter_logits}, 1), torch::Tensor(),
                              torch::Tensor());
  };
  // Every row the same distribution: no information, whatever its entropy.
  CHECK(losses->UtteranceInformation(dist(torch::randn({1, V}).repeat({6, 1}))).item<double>() == Approx(0).margin(1e-5));
  // Three rows each certain of a different symbol: log 3 nats.
  auto certain = torch::full({3, V}, -30.f);
  for (int r = 0; r < 3; ++r) certain[r][r] = 30.f;
  CHECK(losses->UtteranceInformation(dist(certain)).item<double>() == Approx(std::log(3.0)).margin(1e-4));
  // A run step with signalling reports the statistic.
  const auto st = a2c.Update();
  bool found = false;
  for (const auto& [name, v] : st.filter_stats) found |= name == "utterance_info" && std::isfinite(v) && v >= -1e-6;
  CHECK(found);
}

TEST_CASE("differentiable messages: straight-through values, gradients into the speaker's step before", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");  // 2 agents, vocab 10, messages on the goal channel
  scenarios::VectorEnv env(s, 1, 0);
  torch::manual_seed(0);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2C a2c(env, policy, A2COptions{});
  const auto losses = Attach(a2c, Differentiable());
  const int V = 10, T = 3, N = 2;  // one instance, rows = its two agents
  // Agent 0 says 3 at t = 0 and agent 1 says 7; at t = 1 each hears the other's symbol; at t = 2
  // agent 0's message did not arrive (withheld or a new episode).
  auto said = torch::tensor({{3, 7}, {1, 2}, {4, 5}}, torch::kInt64);
  auto goal = torch::zeros({T, N, V});
  goal[1][1][3] = 1;  // listener 1 hears speaker 0's symbol of t = 0
  goal[1][0][7] = 1;  // listener 0 hears speaker 1's symbol of t = 0
  goal[2][0][2] = 1;  // listener 0 hears speaker 1's symbol of t = 1; listener 1 hears nothing
  auto probs = torch::softmax(torch::randn({T, N, V}), -1).requires_grad_(true);
  const auto out = losses->StraightThrough(goal, probs, said);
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
  CHECK_THROWS_WITH(Attach(ta, Differentiable()), Catch::Contains("/agent/comm/differentiable"));
}

TEST_CASE("goal prediction: cross-entropy over delivered blocks, gradients into the speakers", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");  // labels: the target the other must reach (3 values)
  scenarios::VectorEnv env(s, 1, 0);
  torch::manual_seed(0);
  Policy policy(testing::ShapeOf(env), NetworkOptions{});
  A2C a2c(env, policy, A2COptions{});
  const int64_t before = static_cast<int64_t>(policy->parameters().size());
  const auto losses = Attach(a2c, Predict(1.0));
  REQUIRE(losses);
  CHECK(static_cast<int64_t>(policy->parameters().size()) == before + 2);  // the head's weight and bias
  const int V = 10, T = 2, N = 2;
  auto said = torch::tensor({{3, 7}, {1, 2}}, torch::kInt64);
  auto goal = torch::zeros({T, N, V});
  goal[1][1][3] = 1;  // listener 1 hears speaker 0's symbol 3; listener 0 hears nothing at t = 1
  goal[0][0][5] = 1;  // at t = 0 listener 0 hears symbol 5 (spoken before this rollout: no gradient path)
  // Labels per row at t: speaker 0's label is 2, speaker 1's is 0 (row 1's label at t = 0 is undefined).
  auto labels = torch::tensor({{{2}, {-1}}, {{2}, {0}}}, torch::kInt64);
  auto probs = torch::softmax(torch::randn({T, N, V}), -1).requires_grad_(true);
  const auto st = losses->StraightThrough(goal, probs, said);
  double accuracy = -1;
  const auto loss = losses->GoalPredictionLoss(st, labels, &accuracy);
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
    Attach(c, Predict(1.0));
    c.LoadCheckpoint(path);
    CHECK(c.Update().policy_loss == a2c.Update().policy_loss);  // the same next update
  }
  std::remove(path.c_str());
  // A scenario without labels is refused by name.
  auto t = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv tenv(t, 1, 0);
  Policy tp(testing::ShapeOf(tenv), NetworkOptions{});
  A2C ta(tenv, tp, A2COptions{});
  CHECK_THROWS_WITH(Attach(ta, Predict(1.0)), Catch::Contains("/agent/comm/predict_goal"));
}

TEST_CASE("action-level KL: KL(pi(a|s,m) || pi(a|s)) with the habit detached; zero when messages are ignored", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");  // 2 agents, one block of 10 symbols each
  scenarios::VectorEnv env(s, 2, 0);
  torch::manual_seed(4);
  NetworkOptions net;
  net.bottleneck = "none";  // the actor reads [h, messages]: its goal weights decide how much they matter
  Policy policy(testing::ShapeOf(env), net);
  A2C a2c(env, policy, A2COptions{});
  const auto losses = Attach(a2c, ActionCost());
  REQUIRE(losses != nullptr);
  CHECK(losses->PricesActions());
  const int T = 2, N = 4, V = 10, O = testing::ShapeOf(env).obs_shape[0];
  const auto obs = torch::randn({T, N, O});
  auto goal = torch::zeros({T, N, V});
  goal[0][0][3] = 1, goal[0][2][5] = 1, goal[1][1][9] = 1, goal[1][3][0] = 1;  // one row hears nothing at t = 1
  {
    torch::NoGradGuard ng;
    for (auto& p : policy->named_parameters()) {  // messages that move the actions (the logits start tiny)
      if (p.key().find("actor.0.weight") != std::string::npos) p.value().narrow(1, p.value().size(1) - V, V).mul_(20.0);
      if (p.key() == "logits.weight") p.value().mul_(100.0);
    }
  }
  const auto starts = torch::zeros({T, N});
  Rollout r{obs, goal, starts, torch::Tensor(), torch::Tensor(), torch::zeros({T, N, 2}, torch::kInt64), torch::Tensor()};
  auto out = policy->Sequence(obs, goal, torch::Tensor(), starts, torch::Tensor());
  losses->Prepare(*policy, r, &out);
  const auto terms = losses->Terms(out);
  REQUIRE(terms.size() == 1);
  CHECK(terms[0].stat == "action_kl");
  CHECK(terms[0].times_beta);
  // The value: the mean over rows and steps of KL(pi(.|s,m) || pi(.|s,0)), by hand.
  PolicyOutput habit = [&] {
    torch::NoGradGuard ng;
    return policy->Sequence(obs, torch::zeros_like(goal), torch::Tensor(), starts, torch::Tensor());
  }();
  const auto by_hand = out.dist.KL(habit.dist);
  CHECK(terms[0].value.item<double>() == Approx(by_hand.mean().item<double>()));
  CHECK(by_hand[0].item<float>() > 1e-3f);  // a row that hears a message pays
  CHECK(std::abs(by_hand[N + 2].item<float>()) < 1e-6f);  // a row that hears nothing pays nothing
  // The gradient: the habit side detached, so it equals the gradient with the habit held constant
  // and differs from the gradient through both sides.
  auto grads = [&](const torch::Tensor& loss) {
    policy->zero_grad();
    loss.backward();
    std::vector<torch::Tensor> g;
    for (const auto& p : policy->parameters()) g.push_back(p.grad().defined() ? p.grad().clone() : torch::zeros_like(p));
    return g;
  };
  const auto g_term = grads(terms[0].value);
  const auto out2 = policy->Sequence(obs, goal, torch::Tensor(), starts, torch::Tensor());
  const auto g_ref = grads(out2.dist.KL(habit.dist).mean());
  const auto out3 = policy->Sequence(obs, goal, torch::Tensor(), starts, torch::Tensor());
  const auto both = policy->Sequence(obs, torch::zeros_like(goal), torch::Tensor(), starts, torch::Tensor());
  const auto g_both = grads(out3.dist.KL(both.dist).mean());
  double diff_ref = 0, diff_both = 0;
  for (size_t k = 0; k < g_term.size(); ++k) {
    diff_ref += (g_term[k] - g_ref[k]).abs().sum().item<double>();
    diff_both += (g_term[k] - g_both[k]).abs().sum().item<double>();
  }
  CHECK(diff_ref < 1e-5);
  CHECK(diff_both > 1e-3);
  // StepCost at acting time is the same KL for one step.
  const auto step_out = policy->Infer(obs[0], goal[0], torch::Tensor(), torch::Tensor(), false);
  const auto cost = losses->StepCost(*policy, obs[0], goal[0], torch::Tensor(), torch::Tensor(), step_out);
  CHECK(torch::allclose(cost, by_hand.narrow(0, 0, N).detach(), 1e-4, 1e-6));
  // A policy that ignores its messages pays nothing.
  {
    torch::NoGradGuard ng;
    for (auto& p : policy->named_parameters())
      if (p.key().find("actor.0.weight") != std::string::npos) p.value().narrow(1, p.value().size(1) - V, V).zero_();
  }
  auto deaf = policy->Sequence(obs, goal, torch::Tensor(), starts, torch::Tensor());
  losses->Prepare(*policy, r, &deaf);
  CHECK(std::abs(losses->Terms(deaf)[0].value.item<double>()) < 1e-7);
  // A scenario without messages is refused by name.
  auto t = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv tenv(t, 1, 0);
  Policy tp(testing::ShapeOf(tenv), NetworkOptions{});
  A2C ta(tenv, tp, A2COptions{});
  CHECK_THROWS_WITH(Attach(ta, ActionCost()), Catch::Contains("/agent/comm/kl_cost"));
}

TEST_CASE("action-level KL in A2C: beta 0 trains as the latent form; beta > 0 prices it and reports action_kl", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");
  auto run = [&](const std::string& cost, double beta) {
    scenarios::VectorEnv env(s, 4, 7);
    torch::manual_seed(7);
    Policy policy(testing::ShapeOf(env), NetworkOptions{});
    A2COptions o;
    o.common.seed = 7;
    o.common.beta = beta;
    A2C a2c(env, policy, o);
    CommOptions c;
    c.kl_cost = cost;
    c.predict_goal = cost == "latent" ? 1e-12 : 0.0;  // the latent form on the same (autograd) backend
    Attach(a2c, c);
    std::vector<double> out;
    double action_kl = -1;
    for (int u = 0; u < 6; ++u) {
      const auto st = a2c.Update();
      out.push_back(st.policy_loss);
      for (const auto& [name, v] : st.filter_stats)
        if (name == "action_kl") action_kl = v;
    }
    out.push_back(action_kl);
    return out;
  };
  const auto latent0 = run("latent", 0.0), action0 = run("action", 0.0), action1 = run("action", 0.5);
  for (int u = 0; u < 6; ++u) CHECK(latent0[u] == Approx(action0[u]).epsilon(1e-5));
  CHECK(latent0[6] == -1);  // no such statistic in the latent form
  CHECK(action0[6] >= 0);
  CHECK(action1[6] >= 0);
  CHECK(std::isfinite(action1[6]));
  bool differ = false;
  for (int u = 1; u < 6; ++u) differ = differ || action1[u] != action0[u];
  CHECK(differ);  // beta > 0: the reward and the loss carry the cost
}

TEST_CASE("learned habit: distillation moves it to the mean policy over messages; the gate and the cost use it", "[comm]") {
  auto s = scenarios::MakeScenario("particles/reference");
  scenarios::VectorEnv env(s, 2, 0);
  torch::manual_seed(5);
  NetworkOptions net;
  net.bottleneck = "none";
  Policy policy(testing::ShapeOf(env), net);
  A2C a2c(env, policy, A2COptions{});
  CommOptions o;
  o.habit = "learned";
  const auto losses = Attach(a2c, o);
  REQUIRE(losses != nullptr);
  CHECK(!losses->PricesActions());
  const int V = 10, O = testing::ShapeOf(env).obs_shape[0];
  {
    torch::NoGradGuard ng;
    for (auto& p : policy->named_parameters()) {
      if (p.key().find("actor.0.weight") != std::string::npos) p.value().narrow(1, p.value().size(1) - V, V).mul_(20.0);
      if (p.key() == "logits.weight") p.value().mul_(100.0);
    }
  }
  // Two states, each seen with two different messages: the habit should become the average of
  // the policy's two distributions at each state.
  const auto states = torch::randn({2, O});
  const auto obs = states.repeat_interleave(2, 0).view({1, 4, O});
  auto goal = torch::zeros({1, 4, V});
  goal[0][0][1] = 1, goal[0][1][8] = 1, goal[0][2][3] = 1, goal[0][3][6] = 1;
  const auto starts = torch::zeros({1, 4});
  Rollout r{obs, goal, starts, torch::Tensor(), torch::Tensor(), torch::zeros({1, 4, 2}, torch::kInt64), torch::Tensor()};
  std::vector<torch::Tensor> habit_params;
  for (const auto& p : policy->named_parameters())
    if (p.key().rfind("habit.", 0) == 0) habit_params.push_back(p.value());
  REQUIRE(habit_params.size() == 6);  // three linear layers
  torch::optim::Adam opt(habit_params, torch::optim::AdamOptions(1e-2));
  double last = 0;
  for (int k = 0; k < 600; ++k) {
    auto out = policy->Sequence(obs, goal, torch::Tensor(), starts, torch::Tensor());
    losses->Prepare(*policy, r, &out);
    const auto terms = losses->Terms(out);
    REQUIRE(terms.size() == 1);
    CHECK(terms[0].stat == "habit_distill");
    for (auto& p : policy->parameters())  // the gradients are views into one flat buffer: zeroed in place
      if (p.grad().defined()) p.mutable_grad().zero_();
    terms[0].value.backward();
    if (k == 0)  // the policy side is detached: only the habit receives a gradient
      for (const auto& p : policy->named_parameters())
        if (p.key().rfind("habit.", 0) != 0 && p.value().grad().defined())
          CHECK(p.value().grad().abs().sum().item<float>() == 0.f);
    opt.step();
    last = terms[0].value.item<double>();
  }
  torch::NoGradGuard ng;
  const auto pi = policy->Sequence(obs, goal, torch::Tensor(), starts, torch::Tensor());
  const auto mean_pi = pi.dist.log_probs()[0].exp().view({2, 2, -1}).mean(1);  // [2 states, moves]
  const auto habit = losses->Habit(states).log_probs()[0].exp();
  CHECK((habit - mean_pi).abs().max().item<float>() < 0.02f);
  CHECK(last > 0);  // the minimum is the mean's Jensen gap, not zero
  // The gate compares each message with the learned habit.
  comm::MessageGate gate(1, 0.0);
  losses->ConnectFilter(gate);
  CHECK(gate.learned_habit());
  gate.Apply(*policy, obs[0], goal[0], torch::Tensor());
  const auto by_hand = pi.dist.KL(losses->Habit(obs[0])).clamp_min(0.0);
  CHECK(torch::allclose(gate.last_kl().view({-1}), by_hand, 1e-4, 1e-6));
  // A scenario with box actions cannot share one habit network.
  auto c = scenarios::MakeScenario("particles/reference", Json{{"movement", "continuous"}});
  scenarios::VectorEnv cenv(c, 1, 0);
  Policy cp(testing::ShapeOf(cenv), NetworkOptions{});
  A2C ca(cenv, cp, A2COptions{});
  CHECK_THROWS_WITH(Attach(ca, o), Catch::Contains("/agent/comm/habit"));
}

TEST_CASE("learned habit: a checkpoint holds it and the run continues exactly", "[comm][checkpoint]") {
  auto s = scenarios::MakeScenario("particles/reference");
  CommOptions o;
  o.habit = "learned";
  o.kl_cost = "action";
  auto make = [&](scenarios::VectorEnv& env, uint64_t seed) {
    torch::manual_seed(seed);
    Policy policy(testing::ShapeOf(env), NetworkOptions{});
    A2COptions ao;
    ao.common.seed = seed;
    auto a = std::make_unique<A2C>(env, policy, ao);
    Attach(*a, o);
    return a;
  };
  scenarios::VectorEnv ea(s, 4, 3), eb(s, 4, 99);
  auto a = make(ea, 3);
  for (int u = 0; u < 4; ++u) a->Update();
  a->SaveCheckpoint(Tmp("habit.pt"));
  const auto next = a->Update();
  auto b = make(eb, 99);
  b->LoadCheckpoint(Tmp("habit.pt"));
  const auto resumed = b->Update();
  CHECK(resumed.policy_loss == next.policy_loss);
  double d_next = -1, d_resumed = -2;
  for (const auto& [n, v] : next.filter_stats)
    if (n == "habit_distill") d_next = v;
  for (const auto& [n, v] : resumed.filter_stats)
    if (n == "habit_distill") d_resumed = v;
  CHECK(d_next >= 0);
  CHECK(d_resumed == d_next);
  std::remove(Tmp("habit.pt").c_str());
}
