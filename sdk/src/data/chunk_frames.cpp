// Re-basing recorded action chunks into the frame the effector decodes them in (chunk_frames.hpp).
#include "vtla/data/chunk_frames.hpp"

#include "vtla/core/error.hpp"

namespace vtla {

ChunkFrame chunk_frame(const EndEffector& effector) {
  const ConfigNode c = effector.decoding_config();
  const ConfigNode* r = c.is_map() ? c.find("relative_to") : nullptr;
  if (!r) return ChunkFrame::Absolute;
  const std::string v = r->as_string();
  if (v == "chunk_start") return ChunkFrame::ChunkStart;
  if (v == "previous") return ChunkFrame::Previous;
  throw Error(r->loc().str(), "relative_to '" + v + "' is not one of chunk_start, previous");
}

const char* chunk_frame_name(ChunkFrame frame) {
  switch (frame) {
    case ChunkFrame::ChunkStart: return "chunk_start";
    case ChunkFrame::Previous: return "previous";
    default: return "absolute";
  }
}

RobotState robot_state_from_q(const EndEffector& effector, const float* q, int64_t n) {
  const int64_t arm = effector.arm_chain().dof();
  const int64_t eff = static_cast<int64_t>(effector.effector_joint_names().size());
  if (n != arm + eff)
    throw Error("robot_q", "a row has " + std::to_string(n) + " joints; the effector has " + std::to_string(arm) +
                               " arm + " + std::to_string(eff) + " effector joints");
  RobotState s;
  s.arm_q.resize(arm);
  s.effector_q.resize(eff);
  for (int64_t i = 0; i < arm; ++i) s.arm_q[i] = q[i];
  for (int64_t i = 0; i < eff; ++i) s.effector_q[i] = q[arm + i];
  return s;
}

Eigen::MatrixXd rebase_chunk(const EndEffector& effector, const Eigen::MatrixXd& recorded, const std::vector<RobotState>& states) {
  const ChunkFrame frame = chunk_frame(effector);
  const int64_t H = recorded.rows();
  if (recorded.cols() != effector.action_space().dim)
    throw Error("rebase_chunk", "recorded chunk has " + std::to_string(recorded.cols()) + " columns; the effector's actions have " +
                                    std::to_string(effector.action_space().dim));
  if (static_cast<int64_t>(states.size()) != H)
    throw Error("rebase_chunk", "a chunk of " + std::to_string(H) + " steps needs as many states, got " + std::to_string(states.size()));
  if (frame == ChunkFrame::Absolute || H == 0) return recorded;

  Eigen::MatrixXd out(H, recorded.cols());
  IkOptions tight;
  tight.position_tolerance = 1e-10;
  tight.rotation_tolerance = 1e-10;
  tight.max_iterations = 500;
  RobotState reference = states[0];
  for (int64_t k = 0; k < H; ++k) {
    const std::string where = "rebase_chunk: step " + std::to_string(k);
    EffectorCommand target;
    try {
      target = effector.decode_poses(recorded.row(k), states[static_cast<size_t>(k)]).at(0);
    } catch (const Error& e) {
      throw e.with_context(where);
    }
    out.row(k) = effector.encode_action(target, reference).transpose();
    if (frame == ChunkFrame::Previous && k + 1 < H) {
      // The next step is decoded from this one's target: a state whose tool is there.
      const IkResult r = effector.arm_chain().inverse(target.tool_pose, states[static_cast<size_t>(k)].arm_q, tight);
      if (!r.converged)
        throw Error(where, "no joint state reaches the step's target tool pose (IK did not converge), so the next step "
                           "cannot be expressed relative to it");
      reference.arm_q = r.q;
      reference.effector_q = target.effector_q.size() ? target.effector_q : states[static_cast<size_t>(k)].effector_q;
    }
  }
  return out;
}

}  // namespace vtla
