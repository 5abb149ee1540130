#pragma once
// Temporal ensembling of overlapping action chunks (ACT, Zhao et al. 2023): when several chunks
// predicted a command for the same control tick, the tick executes their weighted mean with
//   w_i = exp(-m * i),  i = 0 the OLDEST prediction for that tick,
// normalised to sum 1 (ACT's default m = 0.01: nearly uniform; a larger m favours the older
// predictions, i.e. smoother, slower to react). Sim-free, no LibTorch.
//
//   std::vector<double> w = ensemble_weights(3, 0.01);          // {0.3367, 0.3333, 0.3300}
//   EffectorCommand c = blend_commands({oldest, middle, newest}, w);
#include <cstddef>
#include <vector>

#include "vtla/core/robot_types.hpp"
#include "vtla/export.hpp"

namespace vtla {

// The n weights, oldest prediction first, normalised to sum 1. m >= 0 (an Error otherwise).
VTLA_API std::vector<double> ensemble_weights(size_t n, double m);

// The weighted mean of commands for one tick (weights >= 0, any positive sum; one per command):
//   tool position, gripper_width, arm_q and effector_q: weighted arithmetic means;
//   tool rotation: the weighted quaternion mean, each quaternion sign-aligned with the first
//   (q and -q are one rotation) before summing, then normalised. For the close rotations of
//   overlapping chunks this is the chordal L2 mean up to second order (Markley et al.'s
//   eigenvector mean without the eigen-solve);
//   ik_converged: all converged; clamped: any clamped.
// An empty list, a weight count that differs, or joint vectors of different widths (an arm_q
// present in one and not another) are an Error.
VTLA_API EffectorCommand blend_commands(const std::vector<EffectorCommand>& commands, const std::vector<double>& weights);

}  // namespace vtla
