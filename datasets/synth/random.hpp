#pragma once
// A small, portable random generator (splitmix64 seeding + xoshiro256**), with its own uniform and
// normal draws: the standard library's distributions differ between implementations, this does
// not, so a preset and seed give the same world everywhere.
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <vector>

#include "src/core/splitmix.hpp"

namespace sot::synth {

/// One step of the splitmix64 generator: advances the state x and returns its output.
inline std::uint64_t splitmix64(std::uint64_t& x) {
  const std::uint64_t out = sot::splitmix64(x);
  x += kSplitmix64Gamma;
  return out;
}

/// Seed of a sub-stream: a hash of a parent seed and a list of integers (scene, keyframe, camera, ...).
inline std::uint64_t derive_seed(std::uint64_t seed, std::initializer_list<std::uint64_t> parts) {
  std::uint64_t x = seed ^ 0x5DEECE66Dull;
  std::uint64_t h = splitmix64(x);
  for (std::uint64_t p : parts) {
    x = h ^ (p + 0x632BE59BD9B4E019ull);
    h = splitmix64(x);
  }
  return h;
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed) {
    for (auto& v : s_) v = splitmix64(seed);
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [lo, hi] (inclusive).
  int integer(int lo, int hi) { return lo + static_cast<int>(uniform() * (hi - lo + 1)); }
  bool chance(double p) { return uniform() < p; }
  /// Standard normal (Box-Muller, one value per call).
  double normal() {
    const double u1 = 1.0 - uniform(), u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
  }
  double normal(double mean, double sd) { return mean + sd * normal(); }
  /// Index drawn with the given (non-negative) weights.
  int pick(const std::vector<double>& weights) {
    double total = 0;
    for (double w : weights) total += w;
    double u = uniform() * total;
    for (std::size_t i = 0; i < weights.size(); ++i) {
      if (u < weights[i]) return static_cast<int>(i);
      u -= weights[i];
    }
    return static_cast<int>(weights.size()) - 1;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace sot::synth
