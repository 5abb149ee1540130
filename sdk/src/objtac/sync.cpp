// Timestamp synchronisation of video frames with tactile samples (docs/data.md, "Sync rule").
#include <algorithm>
#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/objtac/format.hpp"

namespace vtla {

std::vector<int64_t> sync_indices(const std::vector<double>& video_ts, const std::vector<double>& tactile_ts,
                                  const SyncOptions& options) {
  if (!(options.tolerance_s >= 0.0)) throw Error("sync", "tolerance_s must be >= 0");
  std::vector<int64_t> out(video_ts.size(), -1);
  if (tactile_ts.empty()) return out;
  const int64_t N = static_cast<int64_t>(tactile_ts.size());
  for (size_t f = 0; f < video_ts.size(); ++f) {
    const double v = video_ts[f];
    // First tactile sample strictly after v; the candidate "latest not after" is the one before it.
    const int64_t after = std::upper_bound(tactile_ts.begin(), tactile_ts.end(), v) - tactile_ts.begin();
    int64_t best = -1;
    if (options.rule == SyncRule::LatestNotAfter) {
      best = after - 1;
    } else {
      const int64_t before = after - 1;  // <= v
      if (before < 0) best = after;
      else if (after >= N) best = before;
      else best = (v - tactile_ts[before] <= tactile_ts[after] - v) ? before : after;  // ties: earlier
    }
    if (best >= 0 && best < N && std::fabs(tactile_ts[best] - v) <= options.tolerance_s) out[f] = best;
  }
  return out;
}

}  // namespace vtla
