// File: rng.h
// Rng: the one source of randomness in vts. It is explicit (passed by reference, never global),
// seeded per session or episode, and produces the same stream for the same seed on one build.
// Distributions are implemented here rather than with <random>'s, whose algorithms differ between
// standard libraries; that keeps results reproducible across toolchains too.
#pragma once

#include <cmath>
#include <cstdint>

namespace vts {

class Rng {
 public:
  explicit Rng(uint64_t seed = 0) { Seed(seed); }

  // Re-seeds with SplitMix64 so that nearby seeds give unrelated streams.
  void Seed(uint64_t seed) {
    for (uint64_t& word : state_) {
      seed += 0x9E3779B97F4A7C15ull;
      uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      word = z ^ (z >> 31);
    }
    has_spare_normal_ = false;
  }

  // xoshiro256** step: 64 random bits.
  uint64_t NextU64() {
    const uint64_t result = RotateLeft(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = RotateLeft(state_[3], 45);
    return result;
  }

  // Uniform in [0, 1).
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  // Uniform integer in [0, n), 0 < n < 2^31 (multiply-shift on 32 bits; bias below n·2^-32).
  int UniformInt(int n) {
    return static_cast<int>(((NextU64() >> 32) * static_cast<uint64_t>(n)) >> 32);
  }

  bool Bernoulli(double p) { return Uniform() < p; }

  // Standard normal via the Marsaglia polar method.
  double Normal() {
    if (has_spare_normal_) {
      has_spare_normal_ = false;
      return spare_normal_;
    }
    double u, v, s;
    do {
      u = 2.0 * Uniform() - 1.0;
      v = 2.0 * Uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double scale = std::sqrt(-2.0 * std::log(s) / s);
    spare_normal_ = v * scale;
    has_spare_normal_ = true;
    return u * scale;
  }
  double Normal(double mean, double stddev) { return mean + stddev * Normal(); }

  // A child generator whose stream is independent of this one's future draws.
  Rng Fork() { return Rng(NextU64()); }

  // The complete generator state, so that a session moved to another process continues the very
  // same stream (the Marsaglia spare included).
  struct State {
    uint64_t words[4] = {0, 0, 0, 0};
    double spare_normal = 0.0;
    bool has_spare_normal = false;
    bool operator==(const State&) const = default;
  };
  State state() const {
    State s;
    for (int i = 0; i < 4; ++i) s.words[i] = state_[i];
    s.spare_normal = spare_normal_;
    s.has_spare_normal = has_spare_normal_;
    return s;
  }
  // xoshiro256** must not be all zero: false (and no change) for such a state.
  bool set_state(const State& s) {
    if ((s.words[0] | s.words[1] | s.words[2] | s.words[3]) == 0) return false;
    for (int i = 0; i < 4; ++i) state_[i] = s.words[i];
    spare_normal_ = s.spare_normal;
    has_spare_normal_ = s.has_spare_normal;
    return true;
  }

 private:
  static uint64_t RotateLeft(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  uint64_t state_[4];
  double spare_normal_ = 0.0;
  bool has_spare_normal_ = false;
};

}  // namespace vts
