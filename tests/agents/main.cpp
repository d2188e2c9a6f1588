// tests/agents/main.cpp — the Catch2 main of the LibTorch tests: one intra-op thread, as in runs.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <torch/torch.h>

int main(int argc, char* argv[]) {
  torch::set_num_threads(1);
  return Catch::Session().run(argc, argv);
}
