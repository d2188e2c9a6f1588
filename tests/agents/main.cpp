// tests/agents/main.cpp — the Catch2 main of the LibTorch tests: one intra-op thread, as in runs.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "agents/threads.h"

int main(int argc, char* argv[]) {
  infobot::agents::PinThreads();
  return Catch::Session().run(argc, argv);
}
