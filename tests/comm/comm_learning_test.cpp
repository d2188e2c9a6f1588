// tests/comm/comm_learning_test.cpp — on particles/reference, where each agent's target is known
// only to the other agent, a short seeded A2C run that may talk (with the auxiliary goal
// prediction) ends much closer to its targets than the same run with every message withheld.
#include <catch2/catch.hpp>

#include "agents/a2c.h"
#include "comm/losses.h"
#include "tests/agents/learning_util.h"

using namespace infobot;
using namespace infobot::agents;

namespace {
// Mean final distance to the target over the trainer's last episodes, after `updates` updates.
double TrainReference(bool talk, int updates) {
  auto s = scenarios::MakeScenario("particles/reference");
  scenarios::VectorEnv env(s, 16, 3);
  if (!talk) env.WithholdMessages();  // the no-communication setting: the delivery mask withholds every message
  // Seed 2. Over seeds 1-7 the talking run ends at 0.12-0.16 in six; seed 1 starts talking late
  // and ends at 0.44 (measured with the libxsmm matmul backend, when it became the default, on an
  // AVX-512 CPU: libxsmm's JIT target cpx). Each backend, and libxsmm on a CPU with another
  // instruction set, rounds differently and gives each seed another trajectory: on such a machine
  // this seed has about the same 6-in-7 chance of talking in time, not the certainty it has here.
  torch::manual_seed(2);
  NetworkOptions net;
  net.bottleneck = "none";
  Policy policy(testing::ShapeOf(env), net);
  A2COptions o;
  o.common.seed = 2;
  o.common.gamma = 0.9;
  o.common.lr = 2e-3;
  A2C a2c(env, policy, o);
  if (talk) {
    CommOptions c;
    c.predict_goal = 1.0;
    a2c.SetExtension(comm::CommLosses::Make(a2c, c));
  }
  for (int u = 0; u < updates; ++u) a2c.Update();
  double sum = 0;
  for (const auto& e : a2c.episodes()) sum += e.metrics[0];  // final_distance
  return sum / static_cast<double>(a2c.episodes().size());
}
}  // namespace

TEST_CASE("particles/reference: a2c that may talk beats the same run with messages withheld", "[a2c][comm][learning]") {
  const int updates = 8000;  // 640,000 env steps
  const double talk = TrainReference(true, updates), silent = TrainReference(false, updates);
  INFO("final distance: talking " << talk << ", withheld " << silent << " (the landmarks' centroid gives 0.60)");
  CHECK(silent > 0.45);       // without messages the best is the centroid
  CHECK(talk < 0.3);          // with them, the listener goes to its target
  CHECK(talk < silent - 0.2);
}
