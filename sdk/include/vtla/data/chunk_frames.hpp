#pragma once
// Action chunks in the frame the policy decodes them in (docs/data.md, "Action frames").
// Demonstrations record each step's action relative to the robot's state at that step (the expert
// calls encode_action(target, current state)). A policy's effector decodes a chunk differently:
// `relative_to: chunk_start` decodes every step against the state at the chunk's first step, and
// `relative_to: previous` each step against the step before it. Slicing recorded actions into
// chunks would train on targets in the wrong frame for every step after the first, so a chunk is
// re-based through the effector, as openpi's delta-action transform does for absolute actions:
// each step is decoded against its own recorded state into its target, and the targets are
// re-encoded in the decoding frame.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "vtla/core/end_effector.hpp"
#include "vtla/export.hpp"

namespace vtla {

// How an effector references its actions: its decoding_config()'s `relative_to` (chunk_start or
// previous); Absolute when it has none (its actions do not depend on the state).
enum class ChunkFrame { Absolute, ChunkStart, Previous };
VTLA_API ChunkFrame chunk_frame(const EndEffector& effector);
VTLA_API const char* chunk_frame_name(ChunkFrame frame);  // "absolute" | "chunk_start" | "previous"

// A robot_q row (arm joints in chain order, then the effector's joints; episodes.hpp) as a
// RobotState. Error naming the sizes when `n` is not the effector's joint count.
VTLA_API RobotState robot_state_from_q(const EndEffector& effector, const float* q, int64_t n);

// The chunk the effector decodes from states[0] into the targets that `recorded` (H x A, row k
// recorded relative to states[k]) demonstrates. ChunkStart: row k re-encoded against states[0].
// Previous: row 0 against states[0], row k against the target of row k-1 (a state reaching it
// found by IK from states[k-1], to 1e-10 m / rad). Absolute: `recorded` unchanged. Errors name the
// step: a wrong shape, a state count other than H, a NaN, an IK that does not converge.
VTLA_API Eigen::MatrixXd rebase_chunk(const EndEffector& effector, const Eigen::MatrixXd& recorded,
                                      const std::vector<RobotState>& states);

}  // namespace vtla
