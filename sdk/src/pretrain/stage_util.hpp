#pragma once
// Small pieces the representation-learning stages share. Internal to libvtla.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "vtla/core/build_options.hpp"
#include "vtla/core/config.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::pretrain {

// Float32 CPU parameters, randomly initialised from a seed of their own per module index.
BuildOptions stage_build(uint64_t seed, uint64_t module_index);
// The stream of (seed, step, purpose): batches and masks are functions of the step (resume-exact).
uint64_t stage_seed(uint64_t seed, int64_t step, uint64_t purpose = 0);
// `k` distinct entries of `pool`, in draw order (partial Fisher-Yates on a copy).
std::vector<int64_t> sample_without_replacement(const std::vector<int64_t>& pool, int64_t k, std::mt19937_64& rng);
// How many of `texts` the text block's tokenizer cuts at its max_length (they need more tokens,
// counting BOS and the closing "\n"): an embedding-only encoder.text one token longer marks them
// by filling every position.
int64_t count_truncated(PluginRegistry& registry, const ConfigNode& text_block, const std::vector<std::string>& texts);

}  // namespace vtla::pretrain
