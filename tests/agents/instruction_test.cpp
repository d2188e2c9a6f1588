// tests/agents/instruction_test.cpp — the instruction encoder: what it reads of a goal row, its
// gradient into the word embeddings, the policy around it, and a seeded run on the puddle world
// that follows map instructions above chance.
#include "agents/instruction.h"

#include <catch2/catch.hpp>

#include "agents/a2c.h"
#include "agents/policy.h"
#include "gridworld/puddle_world.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {
// Rows of [L ids, length] from word-id lists, the rest of each row set to `pad`.
torch::Tensor Rows(const std::vector<std::vector<int>>& words, int L, float pad = 0.f) {
  auto g = torch::full({static_cast<int64_t>(words.size()), L + 1}, pad);
  for (size_t i = 0; i < words.size(); ++i) {
    for (size_t k = 0; k < words[i].size(); ++k) g[static_cast<int64_t>(i)][static_cast<int64_t>(k)] = words[i][k];
    g[static_cast<int64_t>(i)][L] = static_cast<float>(words[i].size());
  }
  return g;
}
}  // namespace

TEST_CASE("instruction lstm: reads the words up to the length, not the padding; each word matters", "[instruction]") {
  torch::manual_seed(0);
  InstructionEncoder enc(InstructionOptions{10, 6, "lstm", 8, 12});
  auto a = Rows({{1, 2, 3}}, 6, 0.f);
  auto b = Rows({{1, 2, 3}}, 6, 7.f);  // garbage after the third word
  b[0][6] = 3;
  auto c = Rows({{1, 2, 4}}, 6);
  auto d = Rows({{3, 2, 1}}, 6);
  torch::NoGradGuard no_grad;
  const auto ga = enc->forward(a), gb = enc->forward(b), gc = enc->forward(c), gd = enc->forward(d);
  CHECK(ga.sizes() == torch::IntArrayRef({1, 12}));
  CHECK(torch::allclose(ga, gb, 0, 1e-7));
  CHECK((ga - gc).abs().max().item<float>() > 1e-4);
  CHECK((ga - gd).abs().max().item<float>() > 1e-4);  // order matters to the LSTM
  // A damaged row (ids and length out of range) is clamped, not read out of bounds.
  auto bad = Rows({{1, 2, 3}}, 6);
  bad[0][0] = 99, bad[0][6] = 40;
  CHECK(torch::isfinite(enc->forward(bad)).all().item<bool>());
}

TEST_CASE("instruction bow: the mean of the words' embeddings, order-free", "[instruction]") {
  torch::manual_seed(0);
  InstructionEncoder enc(InstructionOptions{10, 6, "bow", 8, 12});
  torch::NoGradGuard no_grad;
  const auto a = enc->forward(Rows({{1, 2, 3}}, 6)), b = enc->forward(Rows({{3, 1, 2}}, 6));
  const auto c = enc->forward(Rows({{1, 2, 3, 3}}, 6));
  auto garbage = Rows({{1, 2, 3}}, 6, 8.f);  // words after the length: not read
  garbage[0][6] = 3;
  CHECK(torch::allclose(a, b, 0, 1e-6));
  CHECK(torch::allclose(a, enc->forward(garbage), 0, 1e-6));
  CHECK((a - c).abs().max().item<float>() > 1e-4);
}

TEST_CASE("instruction encoders: the loss's gradient reaches the embeddings of the words read, not the padding's",
          "[instruction]") {
  for (const char* kind : {"lstm", "bow"}) {
    torch::manual_seed(1);
    InstructionEncoder enc(InstructionOptions{10, 6, kind, 8, 12});
    auto rows = Rows({{1, 5}, {2, 5, 6}}, 6, 9.f);  // word 9 fills every row after its length
    rows[0][6] = 2, rows[1][6] = 3;
    const auto g = enc->forward(rows);
    g.pow(2).sum().backward();
    const auto grad = enc->named_parameters()["embedding.weight"].grad();
    REQUIRE(grad.defined());
    for (int w : {1, 2, 5, 6}) CHECK(grad[w].abs().sum().item<float>() > 0);
    CHECK(grad[9].abs().sum().item<float>() == 0);  // the words after the length are not read
    for (int w : {0, 3, 4, 7}) CHECK(grad[w].abs().sum().item<float>() == 0);  // padding and unused words
  }
}

TEST_CASE("instruction policy: the puddle world's goal goes through the encoder; Infer equals forward; A2C uses autograd",
          "[instruction]") {
  torch::manual_seed(2);
  auto s = scenarios::MakeScenario("gridworld/puddle");
  scenarios::VectorEnv env(s, 4, 3);
  env.Reset();
  const auto shape = testing::ShapeOf(env);
  CHECK(shape.vocabulary == static_cast<int>(gridworld::puddle::Vocabulary().size()));
  CHECK(shape.goal_dim == gridworld::puddle::kMaxLength + 1);
  for (const char* bottleneck : {"kl", "none"}) {
    NetworkOptions o;
    o.bottleneck = bottleneck;
    Policy policy(shape, o);
    CHECK(policy->reads_instruction());
    CHECK(policy->named_parameters().contains("instruction.embedding.weight"));
    EnvTensors io(env);
    const auto eps = torch::randn({4, o.z_dim});
    const auto a = policy->forward(io.Obs(), io.Goal(), torch::Tensor(), eps);
    const auto b = policy->Infer(io.Obs(), io.Goal(), torch::Tensor(), eps);
    CHECK(torch::allclose(a.dist.log_probs()[0].detach(), b.dist.log_probs()[0], 0, 2e-5));
    CHECK(torch::allclose(a.value.detach(), b.value, 0, 2e-5));
    CHECK(torch::allclose(a.kl.detach(), b.kl, 0, 2e-5));
    CHECK(torch::allclose(policy->InferValue(io.Obs(), io.Goal(), torch::Tensor()), b.value, 0, 2e-5));
    A2COptions ao;
    A2C a2c(env, policy, ao);
    a2c.Update();
    CHECK_FALSE(a2c.UsesKernels());
    CHECK(policy->named_parameters()["instruction.embedding.weight"].grad().abs().sum().item<float>() > 0);
  }
}

namespace {
// Mean episode quality (the scenario's metric 1) of the policy's mode action, or of uniform random
// actions when `policy` is empty, over `episodes` fresh episodes.
double MeanQuality(Policy policy, scenarios::ScenarioPtr s, int episodes, uint64_t seed) {
  torch::NoGradGuard no_grad;
  scenarios::VectorEnv env(s, episodes, seed, 1000);
  EnvTensors io(env);
  env.Reset();
  Rng rng(seed);
  std::vector<int> done(static_cast<size_t>(episodes), 0);
  double sum = 0;
  const size_t M = env.info().metric_names.size();
  for (int t = 0; t < s->info().max_episode_steps; ++t) {
    if (policy) {
      auto out = policy->Infer(io.Obs(), io.Goal(), torch::Tensor(), torch::Tensor());
      torch::Tensor d, c;
      out.dist.Mode(&d, &c);
      io.WriteActions(d, c);
    } else {
      for (int i = 0; i < episodes; ++i) env.discrete_actions()[i] = static_cast<int32_t>(rng.UniformInt(4));
    }
    env.Step();
    for (int i = 0; i < episodes; ++i)
      if (!done[static_cast<size_t>(i)] && env.episode_done()[i]) {
        done[static_cast<size_t>(i)] = 1;
        sum += env.episode_metrics()[static_cast<size_t>(i) * M + 1];
      }
  }
  return sum / episodes;
}
}  // namespace

TEST_CASE("instruction learning: A2C with the LSTM encoder follows global instructions on a small puddle world above chance",
          "[instruction][learning]") {
  // 6 repeatables on a 6x6 map: about half the maps have a kind with 3 objects, so the extremes and
  // their neighbours are among the instructions, not only the corners.
  const Json params{{"size", 6}, {"instructions", "global"}, {"repeatable_min", 6}, {"repeatable_max", 6},
                    {"carve_steps", 8}, {"max_steps", 24}, {"observation", "egocentric"}, {"view_size", 11}};
  auto s = scenarios::MakeScenario("gridworld/puddle", params);
  torch::manual_seed(4);
  scenarios::VectorEnv env(s, 16, 4);
  NetworkOptions o;
  o.bottleneck = "none";
  Policy policy(testing::ShapeOf(env), o);
  A2COptions ao;
  ao.common.seed = 4;
  ao.common.gamma = 0.9;
  A2C a2c(env, policy, ao);
  for (int u = 0; u < 2500; ++u) a2c.Update();
  const double trained = MeanQuality(policy, s, 200, 9), chance = MeanQuality(nullptr, s, 200, 9);
  INFO("quality: trained " << trained << ", random " << chance << " after " << a2c.env_steps() << " steps");
  CHECK(trained > chance + 0.3);
}
