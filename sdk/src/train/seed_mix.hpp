#pragma once
// The trainer's seed derivation: splitmix64's finaliser over (seed, indices), so every (seed,
// step, purpose), (seed, sample, camera) or (seed, rank) draws from a stream of its own. Internal
// to libvtla.
#include <cstdint>

namespace vtla::train::detail {

inline uint64_t splitmix64(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The stream of (seed, a, b).
inline uint64_t mix(uint64_t seed, uint64_t a, uint64_t b = 0) {
  return splitmix64(seed + 0x9E3779B97F4A7C15ull * (a + 1) + 0xD1B54A32D192ED03ull * (b + 1));
}

}  // namespace vtla::train::detail
