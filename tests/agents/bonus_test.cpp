// tests/agents/bonus_test.cpp — the exploration bonuses (agents/explore/): each on a hand-made
// case (counts and SimHash keys, the InfoBot KL, ICM's losses and where its gradient goes, RND's
// error on repeated and new states, VIME's information gain against autograd and on a surprising
// transition), each one's state through a checkpoint, and the parameter tables' refusals.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <set>

#include "agents/a2c.h"
#include "agents/ppo.h"
#include "agents/reinforce.h"
#include "agents/explore/count.h"
#include "agents/explore/icm.h"
#include "agents/explore/infobot.h"
#include "agents/explore/make_bonus.h"
#include "agents/explore/rnd.h"
#include "agents/explore/vime.h"
#include "core/error.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {

// A step of rows `obs` -> `next` with discrete actions `a` (one component).
Transition StepOf(const torch::Tensor& obs, const torch::Tensor& next = {}, const torch::Tensor& a = {}) {
  Transition t;
  const int64_t N = obs.size(0);
  t.obs = obs, t.goal = torch::zeros({N, 0}), t.next_obs = next.defined() ? next : obs;
  t.discrete = a.defined() ? a.view({N, 1}) : torch::zeros({N, 1}, torch::kInt64);
  t.box = torch::zeros({N, 0}), t.done = torch::zeros({N});
  return t;
}

BonusOptions Options(const Json& bonus) { return AgentConfig::FromJson(Json{{"bonus", bonus}}, "/agent").bonus; }

using Setup = testing::TmazeA2C;

// Each update's losses, mean bonus and the bonus's named statistics.
std::vector<double> Trace(Trainer& t, int updates) {
  std::vector<double> out;
  for (int u = 0; u < updates; ++u) {
    const auto st = t.Update();
    out.insert(out.end(), {st.policy_loss, st.value_loss, st.entropy, st.bonus});
    for (const auto& [name, v] : st.filter_stats) out.push_back(v);
  }
  return out;
}

}  // namespace

TEST_CASE("count bonus: beta / sqrt(c), c starting at 1 and counting each visit", "[bonus]") {
  CountBonus bonus(0.5);
  const auto a = torch::tensor({{1.f, 0.f}}), b = torch::tensor({{0.f, 1.f}});
  CHECK(bonus.Reward(StepOf(a)).item<float>() == Approx(0.5));
  CHECK(bonus.Reward(StepOf(a)).item<float>() == Approx(0.5 / std::sqrt(2.0)));
  CHECK(bonus.Reward(StepOf(b)).item<float>() == Approx(0.5));
  CHECK(bonus.Reward(StepOf(a)).item<float>() == Approx(0.5 / std::sqrt(3.0)));
  CHECK(bonus.counts().size() == 2);
}

TEST_CASE("SimHash keys: identical observations collide, distant ones do not, near ones share a key", "[bonus]") {
  const auto counts = VisitCounts::SimHash(64, 32, 3);
  torch::manual_seed(0);
  const auto x = torch::randn({1, 64});
  CHECK(counts.Keys(x) == counts.Keys(x.clone()));
  const auto keys = counts.Keys(torch::randn({200, 64}));  // independent draws: distinct 32-bit codes
  CHECK(std::set<uint64_t>(keys.begin(), keys.end()).size() == 200);
  // A perturbation 1e-4 of the norm changes no sign of A x unless a projection is that close to 0.
  const auto near = x + 1e-4 * x.norm() * torch::randn({1, 64}) / 8.0;
  CHECK(counts.Keys(near) == counts.Keys(x));
  // Each bit is sign(a_b . x): flipping x flips every bit.
  CHECK(counts.Keys(-x)[0] == (~counts.Keys(x)[0] & 0xFFFFFFFFull));
  // The count bonus counts keys: the near observation is a second visit.
  CountBonus bonus(1.0, VisitCounts::SimHash(64, 32, 3));
  CHECK(bonus.Reward(StepOf(x)).item<float>() == Approx(1.0));
  CHECK(bonus.Reward(StepOf(near)).item<float>() == Approx(1.0 / std::sqrt(2.0)));
  // With one bit, every observation falls into one of two keys.
  auto one = VisitCounts::SimHash(64, 1, 3);
  for (uint64_t k : one.Keys(torch::randn({50, 64}))) CHECK(k <= 1);
}

TEST_CASE("InfoBot bonus: a frozen encoder from a checkpoint, KL / sqrt(c), or KL alone", "[bonus][checkpoint]") {
  const std::string path = "bonus_test_encoder.pt";
  Setup a(12);
  Trace(*a.a2c, 5);
  a.a2c->SaveCheckpoint(path);
  const auto shape = testing::ShapeOf(a.env);
  auto bonus = InfoBotBonus::FromCheckpoint(path, shape, 2.0);
  agents::EnvTensors io(a.env);
  Transition step = StepOf(io.Obs().slice(0, 0, 1));
  step.goal = io.Goal().slice(0, 0, 1);
  torch::NoGradGuard no_grad;
  const double kl = a.policy->forward(step.obs, step.goal, torch::Tensor(), torch::Tensor()).kl.item<double>();
  REQUIRE(kl > 0);
  CHECK(bonus->Reward(step).item<double>() == Approx(2.0 * kl));
  CHECK(bonus->Reward(step).item<double>() == Approx(2.0 * kl / std::sqrt(2.0)));
  InfoBotBonus alone(InfoBotBonus::FrozenEncoder(path, shape), 2.0, /*counts=*/false);
  for (int i = 0; i < 3; ++i) CHECK(alone.Reward(step).item<double>() == Approx(2.0 * kl));
  alone.Update();
  CHECK(alone.Stats()[1].second == Approx(kl));  // bonus_kl
  NetworkShape other = shape;
  other.goal_dim = 3;
  CHECK_THROWS_WITH(InfoBotBonus::FromCheckpoint(path, other, 1.0), Catch::Contains("was trained on observations/goals"));
  std::remove(path.c_str());
}

TEST_CASE("ICM: the bonus is eta times the forward error; its losses train its own networks only", "[bonus]") {
  IcmOptions o;
  o.feature_dim = 8, o.hidden = 16, o.seed = 4;
  IcmBonus icm(6, {3}, 0, o);
  torch::manual_seed(1);
  const auto obs = torch::rand({12, 6}), next = torch::rand({12, 6});
  const auto act = torch::randint(3, {12}, torch::kInt64);
  const auto step = StepOf(obs, next, act);
  auto [forward, inverse] = icm.Losses(step);
  const auto r = icm.Reward(step);
  CHECK(r.mean().item<double>() == Approx(o.eta * forward.item<double>()).epsilon(1e-4));
  CHECK(inverse.item<double>() == Approx(std::log(3.0)).epsilon(0.3));  // near chance before training
  // The update's gradient reaches phi, the inverse and the forward model, and nothing else: a
  // policy beside it keeps its parameters and has no gradient.
  Setup a(3);
  const auto before = a.policy->parameters()[0].clone();
  icm.Update();
  CHECK(torch::equal(a.policy->parameters()[0], before));
  for (const auto& p : a.policy->parameters()) CHECK((!p.grad().defined() || p.grad().abs().sum().item<double>() == 0));
  for (const auto& child : icm.networks().named_children()) {
    bool moved = false;
    for (const auto& p : child.value()->parameters()) moved = moved || p.grad().abs().sum().item<double>() > 0;
    INFO(child.key());
    CHECK(moved);
  }
  // Trained on the same transitions, both losses fall.
  for (int i = 0; i < 300; ++i) {
    icm.Reward(step);
    icm.Update();
  }
  auto [forward2, inverse2] = icm.Losses(step);
  CHECK(forward2.item<double>() < 0.5 * forward.item<double>());
  CHECK(inverse2.item<double>() < 0.5 * inverse.item<double>());
}

TEST_CASE("RND: the predictor's error falls on a repeated state and stays high on a new one", "[bonus]") {
  RndOptions o;
  o.feature_dim = 16, o.hidden = 32, o.lr = 1e-3, o.seed = 2;
  RndBonus rnd(10, 4, o);
  torch::manual_seed(5);
  const auto seen = torch::rand({4, 10}), fresh = torch::rand({4, 10}) + 1.0;
  const double start = rnd.Error(seen).mean().item<double>();
  for (int i = 0; i < 300; ++i) {
    rnd.Reward(StepOf(seen, seen));
    rnd.Update();
  }
  const double seen_err = rnd.Error(seen).mean().item<double>(), fresh_err = rnd.Error(fresh).mean().item<double>();
  INFO("start " << start << ", repeated " << seen_err << ", new " << fresh_err);
  CHECK(seen_err < 0.05 * start);
  CHECK(fresh_err > 10 * seen_err);
  // The bonus is the raw error over the running std of its discounted sum: finite and positive.
  const auto b = rnd.Reward(StepOf(fresh, fresh));
  CHECK(torch::isfinite(b).all().item<bool>());
  CHECK(b.min().item<double>() > 0);
}

TEST_CASE("VIME: the information gain is 0.5 lambda^2 g^T H^-1 g, per row as autograd computes it", "[bonus]") {
  VimeOptions o;
  o.hidden = 5, o.seed = 9;
  VimeBonus vime(3, {2}, 0, o);
  torch::manual_seed(2);
  const auto step = StepOf(torch::rand({4, 3}), torch::rand({4, 3}), torch::tensor({0, 1, 1, 0}, torch::kInt64));
  const auto x = vime.Inputs(step), target = step.next_obs;
  const auto noise = vime.DrawNoise();
  const auto gains = vime.Gains(x, target, noise);
  auto params = vime.posterior().named_parameters();
  for (int64_t i = 0; i < 4; ++i) {
    for (auto& p : vime.posterior().parameters()) p.mutable_grad() = torch::Tensor();
    vime.Nll(x.slice(0, i, i + 1), target.slice(0, i, i + 1), noise).sum().backward();
    double sum = 0;
    for (const auto& kv : params) {
      const std::string& name = kv.key();
      const auto& g = kv.value().grad();
      const std::string layer = name.substr(name.find('_') + 1);  // "w1", "b1", ...
      const auto sigma = torch::nn::functional::softplus(params[std::string("rho_") + layer]).detach();
      if (name.rfind("mu_", 0) == 0) sum += (g.pow(2) * sigma.pow(2)).sum().item<double>();  // H = 1 / sigma^2
      else {
        const auto sig = torch::sigmoid(params[std::string("rho_") + layer]).detach();
        sum += (g.pow(2) * sigma.pow(2) / (2 * sig.pow(2))).sum().item<double>();  // H = 2 sigmoid^2 / sigma^2
      }
    }
    CHECK(gains[i].item<double>() == Approx(0.5 * o.step_size * o.step_size * sum).epsilon(1e-3));
  }
}

TEST_CASE("VIME: a surprising transition gains more than one the model has learned", "[bonus]") {
  VimeOptions o;
  o.hidden = 16, o.seed = 1, o.lr = 3e-3, o.train_every = 8, o.train_steps = 50, o.batch = 8;
  VimeBonus vime(4, {2}, 0, o);
  torch::manual_seed(3);
  const auto s = torch::rand({8, 4}), a = torch::zeros({8}, torch::kInt64);
  const auto learned = StepOf(s, s * 0.5, a);
  for (int i = 0; i < 40; ++i) {  // 2,000 gradient steps on the one dynamics
    vime.Reward(learned);
    vime.Update();
  }
  const auto surprise = StepOf(s, 1.0 - s * 0.5 + 2.0, a);
  const double repeated = vime.Gains(vime.Inputs(learned), learned.next_obs, vime.DrawNoise()).mean().item<double>();
  const double surprising = vime.Gains(vime.Inputs(surprise), surprise.next_obs, vime.DrawNoise()).mean().item<double>();
  INFO("repeated " << repeated << ", surprising " << surprising);
  CHECK(surprising > 10 * repeated);
  // The bonus is normalised by the median of the trainings' median gains (which fell as the model
  // learned: the learned transition's bonus is now below eta).
  const double median = vime.Stats()[1].second;
  CHECK(median > repeated);
  const auto b = vime.Reward(learned);
  CHECK(b.min().item<double>() > 0);
  CHECK(b.mean().item<double>() < o.eta);
}

TEST_CASE("every bonus's state survives a checkpoint: a resumed run continues exactly", "[bonus][checkpoint]") {
  const std::string path = "bonus_test_resume.pt";
  std::vector<Json> bonuses{
      {{"type", "count"}, {"beta", 0.1}},
      {{"type", "count"}, {"beta", 0.1}, {"key", "simhash"}, {"bits", 12}},
      {{"type", "icm"}, {"feature_dim", 16}, {"hidden", 16}},
      {{"type", "rnd"}, {"feature_dim", 16}, {"hidden", 16}},
      // train_every 70 rows: the checkpoint after 6 updates (240 rows) holds a training's span half
      // done (its gains, the count since) and a pool that has wrapped
      {{"type", "vime"}, {"hidden", 8}, {"train_every", 70}, {"train_steps", 5}, {"pool", 200}},
  };
  {  // the infobot bonus reads an encoder checkpoint: one from a short InfoBot run
    Setup e(12);
    Trace(*e.a2c, 3);
    e.a2c->SaveCheckpoint("bonus_test_resume_encoder.pt");
  }
  bonuses.push_back({{"type", "infobot"}, {"beta", 5.0}, {"checkpoint", "bonus_test_resume_encoder.pt"}});
  bonuses.push_back({{"type", "infobot"}, {"beta", 5.0}, {"checkpoint", "bonus_test_resume_encoder.pt"}, {"key", "simhash"}});
  for (const auto& j : bonuses) {
    DYNAMIC_SECTION(j.dump()) {
      const auto options = Options(j);
      Setup a(7);
      a.a2c->SetBonus(MakeBonus(options, testing::ShapeOf(a.env), 8, 7));
      Trace(*a.a2c, 6);
      a.a2c->SaveCheckpoint(path);
      const auto next = Trace(*a.a2c, 4);
      Setup b(99);  // another seed: the bonus's state must come from the checkpoint
      b.a2c->SetBonus(MakeBonus(options, testing::ShapeOf(b.env), 8, 99));
      b.a2c->LoadCheckpoint(path);
      CHECK(Trace(*b.a2c, 4) == next);
      Setup c(99);  // nor does it continue a run with another bonus
      c.a2c->SetBonus(MakeBonus(Options({{"type", j["type"] == "count" ? "rnd" : "count"}}), testing::ShapeOf(c.env), 8, 1));
      CHECK_THROWS_WITH(c.a2c->LoadCheckpoint(path), Catch::Contains("its bonus is"));
    }
  }
  std::remove(path.c_str());
  std::remove("bonus_test_resume_encoder.pt");
}

TEST_CASE("exact and SimHash counts do not load into each other", "[bonus][checkpoint]") {
  const std::string path = "bonus_test_keys.pt";
  Setup a(7);
  a.a2c->SetBonus(MakeBonus(Options({{"type", "count"}, {"key", "simhash"}}), testing::ShapeOf(a.env), 8, 7));
  Trace(*a.a2c, 2);
  a.a2c->SaveCheckpoint(path);
  Setup b(7);
  b.a2c->SetBonus(MakeBonus(Options({{"type", "count"}}), testing::ShapeOf(b.env), 8, 7));
  CHECK_THROWS_WITH(b.a2c->LoadCheckpoint(path), Catch::Contains("SimHash keys; this run counts exact observations"));
  Setup c(7);
  c.a2c->SetBonus(MakeBonus(Options({{"type", "count"}, {"key", "simhash"}, {"bits", 8}}), testing::ShapeOf(c.env), 8, 7));
  CHECK_THROWS_WITH(c.a2c->LoadCheckpoint(path), Catch::Contains("another \"bits\""));
  std::remove(path.c_str());
}

TEST_CASE("bonus tables: unknown keys, bad values and type-less settings are refused by path", "[bonus][config]") {
  auto refuse = [](const Json& bonus, const std::string& what) {
    CHECK_THROWS_WITH(Options(bonus), Catch::Contains(what));
  };
  refuse({{"type", "icm"}, {"featur_dim", 3}}, "/agent/bonus/featur_dim");
  refuse({{"type", "icm"}, {"featur_dim", 3}}, "feature_dim");
  refuse({{"type", "rnd"}, {"checkpoint", "x.pt"}}, "/agent/bonus/checkpoint");
  refuse({{"type", "count"}, {"key", "md5"}}, "/agent/bonus/key");
  refuse({{"type", "count"}, {"bits", 65}}, "/agent/bonus/bits");
  refuse({{"type", "vime"}, {"pool", 0}}, "/agent/bonus/pool");
  refuse({{"type", "curiosity"}}, "/agent/bonus/type");
  refuse({{"type", "none"}, {"beta", 0.1}}, "/agent/bonus/beta: bonus type \"none\" takes no parameters");
  refuse({{"type", "infobot"}}, "/agent/bonus/checkpoint: the infobot bonus needs the training checkpoint");
  refuse(Json::array(), "/agent/bonus: expected an object");
  const auto icm = Options({{"type", "icm"}});
  CHECK(icm.params.Float("beta") == 0.01);  // each type's own defaults
  CHECK(icm.params.Int("feature_dim") == 288);
  CHECK(Options({{"type", "vime"}}).params.Float("beta") == 0.1);
}

TEST_CASE("PPO and REINFORCE resume a learned bonus exactly; REINFORCE hands it live rows only", "[bonus][checkpoint]") {
  const std::string path = "bonus_test_learners.pt";
  auto make = [](const std::string& algo, scenarios::VectorEnv& env, uint64_t seed) -> std::unique_ptr<Trainer> {
    torch::manual_seed(seed);
    Policy policy(testing::ShapeOf(env), NetworkOptions{});
    if (algo == "ppo") {
      PPOOptions o;
      o.common.seed = seed, o.n_steps = 16;
      return std::make_unique<PPO>(env, policy, o);
    }
    ReinforceOptions o;
    o.common.seed = seed;
    return std::make_unique<Reinforce>(env, policy, o);
  };
  for (const std::string algo : {"ppo", "reinforce"}) {
    DYNAMIC_SECTION(algo) {
      const auto options = Options({{"type", algo == "ppo" ? "rnd" : "icm"}, {"feature_dim", 8}, {"hidden", 8}});
      auto s = scenarios::MakeScenario("gridworld/tmaze");
      scenarios::VectorEnv env_a(s, 4, 5), env_b(s, 4, 6);
      auto a = make(algo, env_a, 5);
      a->SetBonus(MakeBonus(options, testing::ShapeOf(env_a), 4, 5));
      const auto first = Trace(*a, 3);
      CHECK(first[3] > 0);  // the mean bonus per step
      a->SaveCheckpoint(path);
      const auto next = Trace(*a, 2);
      auto b = make(algo, env_b, 6);
      b->SetBonus(MakeBonus(options, testing::ShapeOf(env_b), 4, 6));
      b->LoadCheckpoint(path);
      CHECK(Trace(*b, 2) == next);
    }
  }
  std::remove(path.c_str());
}

namespace {
// Counts the rows it is handed.
struct RowCounter : Bonus {
  int64_t rows = 0;
  std::string name() const override { return "rows"; }
  torch::Tensor Reward(const Transition& step) override {
    rows += step.obs.size(0);
    return torch::ones({step.obs.size(0)});
  }
  void Save(torch::serialize::OutputArchive&) const override {}
  void Load(torch::serialize::InputArchive&) override {}
};
}  // namespace

TEST_CASE("REINFORCE hands a bonus the rows of running episodes only", "[bonus]") {
  auto s = scenarios::MakeScenario("gridworld/tmaze");
  scenarios::VectorEnv env(s, 4, 3);
  torch::manual_seed(3);
  ReinforceOptions o;
  o.common.seed = 3;
  Reinforce r(env, Policy(testing::ShapeOf(env), NetworkOptions{}), o);
  auto counter = std::make_shared<RowCounter>();
  r.SetBonus(counter);
  const auto st = r.Update();  // one episode per row
  int64_t lengths = 0;
  for (const auto& e : r.episodes()) lengths += e.length;
  REQUIRE(r.episodes().size() == 4);
  CHECK(counter->rows == lengths);
  CHECK(st.bonus == Approx(1.0));  // the mean over the rows handed over
}

TEST_CASE("count bonus over state \"obs_goal\": one observation under two goals is two states", "[bonus]") {
  const auto obs = torch::tensor({{1.f, 0.f}, {1.f, 0.f}});
  Transition step = StepOf(obs);
  step.goal = torch::tensor({{2.f}, {3.f}});
  CountBonus plain(1.0), with_goal(1.0, VisitCounts(), /*with_goal=*/true);
  const auto p = plain.Reward(step), g = with_goal.Reward(step);
  CHECK(p[1].item<float>() == Approx(1.0 / std::sqrt(2.0)));  // the second row is the first's second visit
  CHECK(g[1].item<float>() == Approx(1.0));                   // another goal: a first visit
  auto sim = MakeBonus(Options({{"type", "count"}, {"key", "simhash"}, {"state", "obs_goal"}}), NetworkShape{{2}, 1, {3}}, 2, 1);
  CHECK(sim->Reward(step).numel() == 2);  // the projection spans observation and goal
}
