// scenarios/runner/random_run.cpp — see random_run.h.
#include "scenarios/runner/random_run.h"

#include <chrono>
#include <cmath>
#include <iomanip>

#include "scenarios/rng.h"
#include "scenarios/runner/random_policy.h"
#include "scenarios/vector_env.h"

namespace infobot::runner {

EpisodeStats RunRandom(const Experiment& e, uint64_t seed) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  scenarios::VectorEnv env(e.scenario, e.num_envs, seed);
  const auto& info = env.info();
  // The policy's generator is separate from the environments' (index past every instance).
  RandomPolicy policy(info, SeedFor(seed, 1u << 30));

  EpisodeStats s;
  s.seed = seed;
  const size_t M = info.metric_names.size();
  std::vector<double> metric_sum(M, 0.0);
  double sum = 0, sum_sq = 0, len_sum = 0;
  env.Reset();
  const int64_t iterations = e.env_steps / e.num_envs;
  for (int64_t it = 0; it < iterations; ++it) {
    policy.Act(env);
    env.Step();
    for (int i = 0; i < e.num_envs; ++i) {
      if (!env.episode_done()[i]) continue;
      const double r = env.episode_return()[i];
      sum += r;
      sum_sq += r * r;
      len_sum += env.episode_length()[i];
      for (size_t m = 0; m < M; ++m) metric_sum[m] += env.episode_metrics()[i * M + m];
      ++s.episodes;
    }
  }
  s.env_steps = iterations * e.num_envs;
  if (s.episodes > 0) {
    const double n = static_cast<double>(s.episodes);
    s.mean_return = sum / n;
    s.std_return = std::sqrt(std::max(0.0, sum_sq / n - s.mean_return * s.mean_return));
    s.mean_length = len_sum / n;
    for (size_t m = 0; m < M; ++m) s.metric_means[info.metric_names[m]] = metric_sum[m] / n;
  }
  s.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return s;
}

void PrintStats(const Experiment& e, const std::vector<EpisodeStats>& stats, std::ostream& out) {
  out << "experiment " << e.name << ": " << e.scenario->info().name << ", algorithm " << e.algorithm << ", "
      << e.env_steps << " env steps x " << e.num_envs << " envs per seed\n";
  out << std::fixed << std::setprecision(3);
  double mean_of_means = 0;
  for (const auto& s : stats) {
    out << "  seed " << s.seed << ": " << s.episodes << " episodes, return " << s.mean_return << " +- " << s.std_return
        << ", length " << std::setprecision(1) << s.mean_length << std::setprecision(3);
    for (const auto& [k, v] : s.metric_means) out << ", " << k << " " << v;
    out << ", " << std::setprecision(0) << (s.seconds > 0 ? s.env_steps / s.seconds : 0.0) << " env-steps/s"
        << std::setprecision(3) << "\n";
    mean_of_means += s.mean_return;
  }
  if (!stats.empty())
    out << "  mean episode return over " << stats.size() << " seed(s): " << mean_of_means / stats.size() << "\n";
}

}  // namespace infobot::runner
