// fuzz/fuzz_util.h — what every harness shares: the verdict on an exception (a named infobot error
// is the expected answer to bad input; anything else is a bug that stops the fuzzer), the seed
// corpus writer, and the per-input counters printed at exit.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace infobot::fuzz {

// A failure the harness found: printed with the input's context, then abort() so that libFuzzer
// keeps the input as a crash file (crash-<sha1>).
[[noreturn]] inline void Bug(const std::string& what) {
  std::fprintf(stderr, "\nFUZZ BUG: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

// Runs `body`; a ConfigError or RuntimeError (the errors a user sees as one clear line) returns
// false, any other exception is a Bug naming its type and message.
template <typename F>
bool Accepts(const char* stage, F&& body) {
  try {
    body();
    return true;
  } catch (const ConfigError&) {
    return false;
  } catch (const RuntimeError&) {
    return false;
  } catch (const std::exception& e) {
    Bug(std::string(stage) + ": an exception other than ConfigError/RuntimeError escaped: " + e.what());
  } catch (...) {
    Bug(std::string(stage) + ": a non-std exception escaped");
  }
}

// INFOBOT_FUZZ_SEEDS=DIR makes a harness write its seed corpus into DIR (from the real loaders:
// presets, saved states, checkpoints) and exit; scripts/fuzz does this before each run, so the
// corpus always matches the current code.
inline const char* SeedDir() { return std::getenv("INFOBOT_FUZZ_SEEDS"); }
inline void WriteSeed(const std::string& dir, const std::string& name, const std::string& bytes) {
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) Bug("cannot write seed " + dir + "/" + name);
}

}  // namespace infobot::fuzz
