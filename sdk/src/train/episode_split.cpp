// Seeded split of demos into training and validation (episode_split.hpp).
#include "vtla/train/episode_split.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include "vtla/core/error.hpp"

namespace vtla::train {

EpisodeSplit split_episodes(const std::vector<std::string>& demos, double val_fraction, uint64_t seed) {
  if (demos.empty()) throw Error("split_episodes", "no demos to split");
  if (!(val_fraction >= 0 && val_fraction < 1)) throw Error("split_episodes", "val_fraction must be in [0, 1)");
  const size_t n = demos.size();
  size_t n_val = static_cast<size_t>(std::llround(val_fraction * static_cast<double>(n)));
  if (val_fraction > 0 && n >= 2) n_val = std::max<size_t>(n_val, 1);
  n_val = std::min(n_val, n - 1);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::mt19937_64 rng(seed ^ 0x5EED5917ull);
  for (size_t i = n - 1; i > 0; --i) std::swap(order[i], order[std::uniform_int_distribution<size_t>(0, i)(rng)]);
  std::vector<bool> is_val(n, false);
  for (size_t i = 0; i < n_val; ++i) is_val[order[i]] = true;
  EpisodeSplit s;
  for (size_t i = 0; i < n; ++i) (is_val[i] ? s.val : s.train).push_back(demos[i]);
  return s;
}

}  // namespace vtla::train
