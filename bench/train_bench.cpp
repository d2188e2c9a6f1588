// bench/train_bench.cpp — end-to-end A2C throughput with the paper's network (actor 2x128, critic
// 3x128, bottleneck z 16), 16 envs, 5-step rollouts, one LibTorch/OpenBLAS thread.
// Prints env-steps/s, updates/s and the split of an update into environment, forward (rollout
// inference, returns, loss) and backward + optimiser.
//   build/infobot_bench_train [--no-fast] [--matmul NAME] [--network JSON] [--bonus JSON] [scenario] [updates] [scenario params as JSON]
// --network: agent.network as an experiment file writes it (agents/options.h), e.g. MinAtar's network
// {"body": "cnn", "conv": [{"channels": 16, "kernel": 3}], "actor_hidden": [], "critic_hidden": [],
// "bottleneck": "none"}; default the paper's network above.
// --bonus: agent.bonus as an experiment file writes it (agents/explore/bonus_specs.cpp), e.g.
// {"type": "icm"}: the exploration bonus's cost (its part of "forward" in the split).
// --no-fast: A2C's autograd backend (rollouts through forward(), the update through autograd)
// instead of its kernel backend (agents/kernels/, agents/a2c_kernels.cpp). --matmul: the kernels'
// matrix-product backend (agent.matmul: libxsmm, openblas, blis, eigen; default libxsmm).
// Printed besides: the backend as it runs (kernels::MatmulDescription), the BLAS core OpenBLAS
// picked for LibTorch's own operators (OPENBLAS_CORETYPE, an OpenBLAS setting, overrides it) and
// the network's dense layers (in x out), the shapes bench/gemm_bench.cpp times.
#include <dlfcn.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "agents/a2c.h"
#include "agents/explore/make_bonus.h"
#include "agents/threads.h"
#include "scenarios/vector_env.h"

using namespace infobot;

int main(int argc, char** argv) {
  agents::PinThreads();
  bool kernels = true;
  agents::kernels::Matmul matmul = agents::kernels::kDefaultMatmul;
  agents::NetworkOptions network;
  agents::BonusOptions bonus;
  while (argc > 1 && std::string(argv[1]).rfind("--", 0) == 0) {
    const std::string flag = argv[1];
    if (flag == "--no-fast") {
      kernels = false;
    } else if (flag == "--matmul" && argc > 2) {
      try {
        matmul = agents::kernels::ParseMatmul(argv[2]);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "infobot_bench_train: --matmul: %s\n", e.what());
        return 2;
      }
      --argc;
      ++argv;
    } else if (flag == "--bonus" && argc > 2) {
      try {
        bonus = agents::AgentConfig::FromJson(Json{{"bonus", Json::parse(argv[2])}}, "--bonus").bonus;
      } catch (const std::exception& e) {
        std::fprintf(stderr, "infobot_bench_train: --bonus: %s\n", e.what());
        return 2;
      }
      --argc;
      ++argv;
    } else if (flag == "--network" && argc > 2) {
      try {
        network = agents::NetworkOptions::FromJson(Json::parse(argv[2]), "--network");
      } catch (const std::exception& e) {
        std::fprintf(stderr, "infobot_bench_train: --network: %s\n", e.what());
        return 2;
      }
      --argc;
      ++argv;
    } else {
      std::fprintf(stderr, "usage: infobot_bench_train [--no-fast] [--matmul NAME] [--network JSON] [--bonus JSON] [scenario] [updates] [params]\n");
      return 2;
    }
    --argc;
    ++argv;
  }
  const std::string name = argc > 1 ? argv[1] : "gridworld/tmaze";
  const int updates = argc > 2 ? std::atoi(argv[2]) : 2000;
  try {
    auto s = scenarios::MakeScenario(name, argc > 3 ? Json::parse(argv[3]) : Json());
    scenarios::VectorEnv env(s, 16, 0);
    torch::manual_seed(0);
    agents::Policy policy(agents::EnvTensors(env).shape(), network, kernels, matmul);
    agents::A2COptions o;
    agents::A2C a2c(env, policy, o);
    if (auto b = agents::MakeBonus(bonus, policy->shape(), env.num_envs() * env.info().num_agents(), 0)) a2c.SetBonus(b);
    for (int u = 0; u < 50; ++u) a2c.Update();  // warm-up
    double env_s = 0, fwd_s = 0, bwd_s = 0;
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t steps0 = a2c.env_steps();
    for (int u = 0; u < updates; ++u) {
      const auto st = a2c.Update();
      env_s += st.seconds_env;
      fwd_s += st.seconds_forward;
      bwd_s += st.seconds_backward;
    }
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double steps = static_cast<double>(a2c.env_steps() - steps0);
    std::printf("a2c %s %s: 16 envs x 5 steps, %d updates in %.2f s, bonus %s\n", name.c_str(),
                s->params().ToJson().dump().c_str(), updates, total, bonus.type.c_str());
    using CoreName = const char* (*)();
    auto core = reinterpret_cast<CoreName>(dlsym(RTLD_DEFAULT, "openblas_get_corename"));
    std::printf("  path %s, LibTorch's BLAS core %s\n", a2c.UsesKernels() ? "kernels" : "autograd",
                core ? core() : "(not OpenBLAS)");
    if (a2c.UsesKernels()) std::printf("  matmul %s\n", agents::kernels::MatmulDescription(matmul).c_str());
    agents::kernels::Net net;
    if (policy->KernelLayout(&net, /*grads=*/false)) {
      std::printf("  layers (in x out):");
      for (const auto& c : net.body.convs)
        std::printf(" conv %dx%dx%d k%d s%d p%d -> %d", c.C, c.H, c.W, c.k, c.stride, c.pad, c.L.out);
      if (!net.body.empty()) std::printf(" feature %dx%d", net.body.feature.in, net.body.feature.out);
      auto print = [](const char* name, const agents::kernels::Stack& st) {
        std::printf(" %s", name);
        for (const auto& L : st) std::printf(" %dx%d", L.in, L.out);
      };
      print("encoder", net.encoder);
      print("prior", net.prior);
      print("actor", net.actor);
      if (net.logits.out > 0) std::printf(" logits %dx%d", net.logits.in, net.logits.out);
      if (net.mean.out > 0) std::printf(" mean %dx%d", net.mean.in, net.mean.out);
      print("critic", net.critic);
      std::printf("; rows: %d per step, %d per update\n", env.num_envs() * net.agents, 5 * env.num_envs() * net.agents);
    }
    std::printf("  %.0f env-steps/s, %.1f updates/s\n", steps / total, updates / total);
    std::printf("  split: env %.1f%%, forward %.1f%%, backward+optimiser %.1f%%, other %.1f%%\n", 100 * env_s / total,
                100 * fwd_s / total, 100 * bwd_s / total, 100 * (total - env_s - fwd_s - bwd_s) / total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "infobot_bench_train: %s\n", e.what());
    return 2;
  }
  return 0;
}
