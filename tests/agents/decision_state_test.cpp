// tests/agents/decision_state_test.cpp — the paper's central claim in miniature: after training
// with beta > 0 on the tmaze, the bottleneck's KL (how much the goal changes the policy's code)
// is concentrated at the junction, the one cell where the goal decides the action.
#include <catch2/catch.hpp>

#include "agents/a2c.h"
#include "gridworld/tmaze.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {
// Mean KL at cell (x, y) over both goal ends (evaluation mode: the encoder's mean).
double CellKL(Policy& policy, const gridworld::TMaze& t, int x, int y) {
  torch::NoGradGuard no_grad;
  const int A = t.arm_length(), C = t.corridor_length();
  auto obs = torch::zeros({2, t.num_cells()});
  obs.index_put_({torch::indexing::Slice(), t.CellIndex(x, y)}, 1.0);
  auto goal = torch::tensor({{(0.f - x) / (2.f * A), -static_cast<float>(y) / C},
                             {(2.f * A - x) / (2.f * A), -static_cast<float>(y) / C}});
  return policy->forward(obs, goal, torch::Tensor(), torch::Tensor()).kl.mean().item<double>();
}

double TrainAndMeasure(double beta, const std::string& prior, int updates, double* junction, double* corridor, double* success) {
  const uint64_t seed = 4;
  torch::manual_seed(seed);
  auto s = scenarios::MakeScenario("gridworld/tmaze", Json{{"corridor_length", 4}, {"arm_length", 2}});
  const auto& t = static_cast<const gridworld::TMaze&>(*s);
  scenarios::VectorEnv env(s, 16, seed);
  NetworkOptions net;
  net.prior = prior;
  Policy policy(testing::ShapeOf(env), net);
  A2COptions o;
  o.common.seed = seed;
  o.common.beta = beta;
  A2C a2c(env, policy, o);
  for (int u = 0; u < updates; ++u) a2c.Update();
  *success = testing::GreedySuccess(policy, s, 64, 7);
  *junction = CellKL(policy, t, t.arm_length(), 0);
  double sum = 0;
  for (int y = 1; y <= t.corridor_length(); ++y) sum += CellKL(policy, t, t.arm_length(), y);
  *corridor = sum / t.corridor_length();
  return *junction / std::max(*corridor, 1e-12);
}
}  // namespace

TEST_CASE("decision states: the KL at the junction is at least 3x the corridor's", "[decision][learning]") {
  double junction = 0, corridor = 0, success = 0;
  const double ratio = TrainAndMeasure(0.02, "normal", 3000, &junction, &corridor, &success);
  INFO("junction KL " << junction << ", corridor KL " << corridor << ", ratio " << ratio << ", success " << success);
  CHECK(success >= 0.95);
  CHECK(ratio >= 3.0);
}

TEST_CASE("decision states with the learned (state-only) prior", "[decision][learning]") {
  double junction = 0, corridor = 0, success = 0;
  const double ratio = TrainAndMeasure(0.05, "learned", 2000, &junction, &corridor, &success);
  INFO("junction KL " << junction << ", corridor KL " << corridor << ", ratio " << ratio << ", success " << success);
  CHECK(success >= 0.95);
  CHECK(ratio >= 3.0);
}
