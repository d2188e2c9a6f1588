// bench/grid_bench.cpp — gridworld throughput, one thread: steps/s through a VectorEnv (random
// actions, automatic resets included, heap allocations counted over the timed loop) at batch 1 and
// 64, and the cost of one level generation (Env::Reset called directly), for multiroom N6,
// findobj S5 and pacman 11.
//   build/infobot_bench_grid [seconds per row, default 1.0] [only rows whose label contains this]
// Two observation settings per MiniGrid level: MiniGrid's own (7x7 view, ids encoding, the setting
// of the Python figures) and this project's default (multiroom: 3x3 one-hot, as in the paper;
// findobj: 7x7 one-hot). Python MiniGrid on this kind of machine (the figures): MultiRoom-N6
// ~11,000 steps/s with a reset ~0.6 ms, FindObjS5 ~10,000 steps/s.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "core/rng.h"
#include "scenarios/vector_env.h"
#include "tests/alloc_counter.h"

using namespace infobot;
using Clock = std::chrono::steady_clock;

namespace {

struct Row {
  double steps_per_s;
  size_t allocations;
  double episodes_per_s;
};

Row MeasureSteps(const scenarios::ScenarioPtr& s, int batch, double seconds) {
  scenarios::VectorEnv env(s, batch, 1);
  const auto& in = s->info();
  constexpr int kSets = 256;
  const auto& space = in.agents[0].discrete_actions;  // one agent, one discrete component
  INFOBOT_CHECK(in.num_agents() == 1 && space.size() == 1);
  std::vector<int32_t> acts(static_cast<size_t>(kSets) * batch);
  Rng rng(3);
  for (auto& a : acts) space.Sample(rng, &a);
  env.Reset();
  auto step = [&](int64_t k) {
    std::memcpy(env.discrete_actions(), acts.data() + (k % kSets) * batch, sizeof(int32_t) * batch);
    env.Step();
  };
  for (int k = 0; k < 4000 / batch + 10; ++k) step(k);
  int64_t iters = 0, episodes = 0;
  testing::StartCountingAllocations();
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int k = 0; k < 256; ++k) {
      step(iters + k);
      for (int i = 0; i < batch; ++i) episodes += env.episode_done()[i];
    }
    iters += 256;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  const size_t allocs = testing::StopCountingAllocations();
  return {static_cast<double>(iters) * batch / elapsed, allocs, static_cast<double>(episodes) / elapsed};
}

// Seconds per Env::Reset (a new level and its first observation).
double MeasureReset(const scenarios::ScenarioPtr& s, double seconds) {
  auto env = s->MakeEnv(7);
  const auto& in = s->info();
  std::vector<float> obs(in.obs_size()), goal(in.goal_size()), metrics(in.metric_names.size());
  scenarios::EnvIO io;
  io.obs = obs.data();
  io.goal = goal.data();
  io.metrics = metrics.data();
  for (int k = 0; k < 1000; ++k) env->Reset(io);
  int64_t resets = 0;
  const auto t0 = Clock::now();
  double elapsed = 0;
  while (elapsed < seconds) {
    for (int k = 0; k < 1000; ++k) env->Reset(io);
    resets += 1000;
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  return elapsed / static_cast<double>(resets);
}

}  // namespace

int main(int argc, char** argv) {
  const double seconds = argc > 1 ? std::atof(argv[1]) : 1.0;
  struct Config {
    const char* label;
    const char* name;
    Json params;
    double python;  // Python MiniGrid steps/s (0: no reference)
  };
  const Json minigrid_obs = {{"view_size", 7}, {"encoding", "ids"}, {"direction_in_obs", false}};
  Json n6 = {{"num_rooms", 6}, {"max_room_size", 10}}, n6_mg = minigrid_obs;
  n6_mg.update(n6);
  Json s5 = {{"room_size", 5}}, s5_mg = minigrid_obs;
  s5_mg.update(s5);
  const std::vector<Config> configs = {
      {"multiroom N6 S10, MiniGrid obs (7x7 ids)", "gridworld/multiroom", n6_mg, 11000},
      {"multiroom N6 S10, default obs (3x3 one-hot)", "gridworld/multiroom", n6, 11000},
      {"findobj S5, MiniGrid obs (7x7 ids)", "gridworld/findobj", s5_mg, 10000},
      {"findobj S5, default obs (7x7 one-hot)", "gridworld/findobj", s5, 10000},
      {"pacman 11x11 (5x5 window)", "gridworld/pacman", Json{{"size", 11}}, 0},
      {"pacman 6x6 (5x5 window)", "gridworld/pacman", Json{{"size", 6}}, 0},
  };
  std::printf("%-46s %6s %13s %9s %7s %11s %10s\n", "level", "batch", "steps/s", "x Python", "allocs", "episodes/s",
              "reset us");
  const std::string only = argc > 2 ? argv[2] : "";
  for (const auto& c : configs) {
    if (std::string(c.label).find(only) == std::string::npos) continue;
    const auto s = scenarios::MakeScenario(c.name, c.params);
    const double reset = MeasureReset(s, seconds);
    for (int batch : {1, 64}) {
      const Row r = MeasureSteps(s, batch, seconds);
      char ratio[16] = "-";
      if (c.python > 0) std::snprintf(ratio, sizeof ratio, "%.0f", r.steps_per_s / c.python);
      std::printf("%-46s %6d %13.0f %9s %7zu %11.0f %10.2f\n", c.label, batch, r.steps_per_s, ratio, r.allocations,
                  r.episodes_per_s, reset * 1e6);
    }
  }
  std::printf("(Python MiniGrid: MultiRoom-N6 ~11,000 steps/s, reset ~600 us; FindObjS5 ~10,000 steps/s)\n");
  return 0;
}
