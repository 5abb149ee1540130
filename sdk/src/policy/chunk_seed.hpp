#pragma once
// The noise seed of one predicted chunk: a distinct, reproducible stream per (controller seed,
// episode or run seed, chunk index), splitmix-style. Shared by tasks::PolicyController and the
// control loop's policy_predictor, so both sample the same chunks for the same seeds.
#include <cstdint>

namespace vtla::detail {

inline uint64_t chunk_noise_seed(uint64_t seed, uint64_t episode_seed, int64_t chunk) {
  uint64_t z = seed * 0x9E3779B97F4A7C15ULL ^ (episode_seed + 0x632BE59BD9B4E019ULL) ^
               (static_cast<uint64_t>(chunk) * 0xBF58476D1CE4E5B9ULL);
  z = (z ^ (z >> 31)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 29);
}

}  // namespace vtla::detail
