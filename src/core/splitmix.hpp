#pragma once
// splitmix64, the one integer mixer behind every seeded random stream of the project (generator,
// segmentor, virtual cues): identical on every platform and compiler, unlike the standard
// library's distributions.
#include <cstdint>

namespace sot {

inline constexpr std::uint64_t kSplitmix64Gamma = 0x9E3779B97F4A7C15ull;

/// splitmix64's output for the state x: mix(x + gamma).
constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += kSplitmix64Gamma;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

}  // namespace sot
