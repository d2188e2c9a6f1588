// bench/particles_bench.cpp — particle-world throughput, one thread: env-steps/s and agent-steps/s
// for particles/reference (contact-free path and Box2D path) and particles/mordatch (3 agents,
// 3 landmarks, Box2D), batch 1 and 64, with heap allocations counted over the timed loop; and the
// floor, a bare b2World::Step on the same bodies, with our Box2D path as a fraction of it.
//   build/infobot_bench_particles [seconds per row, default 1.0]
// Actions are precomputed random actions (copied in each step), so the figures are the
// environment's, not a policy's. The reference Python MPE runs simple_reference at about 25,000
// env-steps/s per core on this kind of machine (the figure).
#include <box2d/box2d.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "particles/world.h"
#include "core/rng.h"
#include "scenarios/vector_env.h"
#include "tests/alloc_counter.h"

using namespace infobot;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kPythonMpe = 25000.0;

struct Row {
  double env_steps_per_s;
  double agent_steps_per_s;
  size_t allocations;
};

Row Measure(const std::string& name, const Json& params, int batch, double seconds) {
  auto s = scenarios::MakeScenario(name, params);
  scenarios::VectorEnv env(s, batch, 1);
  const auto& in = s->info();
  // 256 precomputed random action sets.
  constexpr int kSets = 256;
  const size_t dn = static_cast<size_t>(batch) * in.discrete_size(), cn = static_cast<size_t>(batch) * in.continuous_size();
  std::vector<int32_t> disc(kSets * dn);
  std::vector<float> cont(kSets * cn);
  Rng rng(3);
  for (int k = 0; k < kSets; ++k) {
    int32_t* d = disc.data() + k * dn;
    float* c = cont.data() + k * cn;
    for (int i = 0; i < batch; ++i)
      for (const auto& a : in.agents) {
        a.discrete_actions.Sample(rng, d);
        d += a.discrete_actions.size();
        a.continuous_actions.Sample(rng, c);
        c += a.continuous_actions.size();
      }
  }
  env.Reset();
  auto step = [&](int k) {
    if (dn) std::memcpy(env.discrete_actions(), disc.data() + (k % kSets) * dn, sizeof(int32_t) * dn);
    if (cn) std::memcpy(env.continuous_actions(), cont.data() + (k % kSets) * cn, sizeof(float) * cn);
    env.Step();
  };
  for (int k = 0; k < 2000 / batch + 10; ++k) step(k);  // warm-up
  int64_t iters = 0;
  testing::StartCountingAllocations();
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int k = 0; k < 256; ++k) step(static_cast<int>(iters + k));
    iters += 256;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  const size_t allocs = testing::StopCountingAllocations();
  const double env_steps = static_cast<double>(iters) * batch;
  return {env_steps / elapsed, env_steps * in.num_agents() / elapsed, allocs};
}

// A bare b2World::Step on particles/reference's bodies with Box2D contacts and solid landmarks
// (2 dynamic bullet circles, 3 static circles, the same world settings), bodies moving at moderate
// speed and put back every 25 steps like an episode reset. Returns seconds per step.
double BareBox2DStep(double seconds) {
  particles::WorldDef d;
  d.contacts = particles::Contacts::kBox2D;
  std::vector<particles::BodyDef> bodies(2);
  for (int l = 0; l < 3; ++l) bodies.push_back({0.05f, 1.f, particles::Shape::kCircle, false, true});
  particles::World w(d, bodies);
  b2World* b2 = w.box2d();
  std::vector<b2Body*> list;
  for (b2Body* b = b2->GetBodyList(); b; b = b->GetNext()) list.push_back(b);
  Rng rng(5);
  auto reset = [&] {
    for (b2Body* b : list) {
      b->SetTransform(b2Vec2(static_cast<float>(rng.Uniform(-4, 4)), static_cast<float>(rng.Uniform(-4, 4))), 0.f);
      if (b->GetType() == b2_dynamicBody)
        b->SetLinearVelocity(b2Vec2(static_cast<float>(rng.Uniform(-4, 4)), static_cast<float>(rng.Uniform(-4, 4))));
    }
  };
  reset();
  int64_t steps = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int k = 0; k < 25; ++k) b2->Step(0.1f, 8, 3);
    steps += 25;
    reset();
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return elapsed / static_cast<double>(steps);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  struct Config {
    const char* label;
    const char* name;
    Json params;
  };
  const std::vector<Config> configs = {
      {"reference, contacts none (contact-free path)", "particles/reference", Json::object()},
      {"reference, contacts box2d, solid landmarks", "particles/reference",
       Json{{"contacts", "box2d"}, {"solid_landmarks", true}}},
      {"mordatch 3 agents 3 landmarks, box2d", "particles/mordatch", Json::object()},
      {"mordatch 3 agents 3 landmarks, none", "particles/mordatch", Json{{"contacts", "none"}}},
  };
  std::printf("%-48s %6s %14s %14s %9s %7s\n", "scenario", "batch", "env-steps/s", "agent-steps/s", "x Python", "allocs");
  double box2d_path_b1 = 0;
  for (const auto& c : configs) {
    for (int batch : {1, 64}) {
      const Row r = Measure(c.name, c.params, batch, seconds);
      std::printf("%-48s %6d %14.0f %14.0f %9.1f %7zu\n", c.label, batch, r.env_steps_per_s, r.agent_steps_per_s,
                  r.env_steps_per_s / kPythonMpe, r.allocations);
      if (std::string(c.label).find("solid") != std::string::npos && batch == 1) box2d_path_b1 = r.env_steps_per_s;
    }
  }
  const double bare = BareBox2DStep(seconds);
  std::printf("bare b2World::Step, same bodies (2 dynamic + 3 static): %.3f us/step = %.0f steps/s\n", bare * 1e6,
              1.0 / bare);
  std::printf("our Box2D path (reference, batch 1) as a fraction of the bare step: %.2f\n", box2d_path_b1 * bare);
  std::printf("(Python MPE simple_reference: ~%.0f env-steps/s per core)\n", kPythonMpe);
  return 0;
}
