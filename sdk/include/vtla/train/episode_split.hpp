#pragma once
// Training / validation split by episode, never by frame (docs/training.md, "Data"): frames of one
// demonstration are near-duplicates, so a frame split would validate on what was trained on.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::train {

struct VTLA_API EpisodeSplit {
  std::vector<std::string> train, val;  // each in the order `demos` lists them
};

// round(val_fraction * n) demos go to validation, drawn by a seeded shuffle, at least 1 when
// val_fraction > 0 and n >= 2, and never all of them (training keeps >= 1). The same (demos,
// fraction, seed) always gives the same split. Error for no demos or a fraction outside [0, 1).
VTLA_API EpisodeSplit split_episodes(const std::vector<std::string>& demos, double val_fraction, uint64_t seed);

}  // namespace vtla::train
