// core/rng.h — the one random generator of infobot: xoshiro256** seeded through SplitMix64.
//
// Every environment instance owns one, seeded from (run seed, instance index) with SeedFor(), so a
// batch of B instances equals B separately created instances and nothing depends on global state.
// The distributions are our own (not <random>'s, whose output differs between standard libraries),
// so a seed gives the same trajectory with any compiler.
#pragma once

#include <cmath>
#include <cstdint>

namespace infobot {

inline uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The generator seed of instance `index` of a run seeded with `seed`.
inline uint64_t SeedFor(uint64_t seed, uint64_t index) {
  uint64_t s = seed;
  const uint64_t a = SplitMix64(s);
  uint64_t t = index ^ 0xD1B54A32D192ED03ull;
  return a ^ SplitMix64(t);
}

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { Seed(seed); }
  void Seed(uint64_t seed) {
    uint64_t s = seed;
    for (auto& w : s_) w = SplitMix64(s);
  }
  // The full generator state (for checkpoints).
  void GetState(uint64_t out[4]) const { for (int i = 0; i < 4; ++i) out[i] = s_[i]; }
  void SetState(const uint64_t in[4]) { for (int i = 0; i < 4; ++i) s_[i] = in[i]; }
  // xoshiro256's one invalid state is all zeros: Next() would return 0 forever (and UniformInt's
  // rejection loop never end). A state read from a file is checked with this first.
  static bool ValidState(const uint64_t s[4]) { return (s[0] | s[1] | s[2] | s[3]) != 0; }
  uint64_t Next() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  // Uniform integer in [0, n), n > 0 (Lemire's multiply-shift with rejection: unbiased).
  uint32_t UniformInt(uint32_t n) {
    uint64_t m = static_cast<uint64_t>(static_cast<uint32_t>(Next() >> 32)) * n;
    uint32_t low = static_cast<uint32_t>(m);
    if (low < n) {
      const uint32_t threshold = static_cast<uint32_t>(-n) % n;
      while (low < threshold) {
        m = static_cast<uint64_t>(static_cast<uint32_t>(Next() >> 32)) * n;
        low = static_cast<uint32_t>(m);
      }
    }
    return static_cast<uint32_t>(m >> 32);
  }
  // Uniform integer in [lo, hi] (inclusive).
  int UniformRange(int lo, int hi) { return lo + static_cast<int>(UniformInt(static_cast<uint32_t>(hi - lo + 1))); }
  // Uniform double in [0, 1).
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  bool Bernoulli(double p) { return Uniform() < p; }
  // Standard normal (Box-Muller; one value per call for simplicity and reproducibility).
  double Normal() {
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

}  // namespace infobot
