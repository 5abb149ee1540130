// Action chunks re-based into the frame the effector decodes them in (chunk_frames.hpp): on a
// recorded expert demonstration, a re-based chunk decoded from its chunk-start state reproduces the
// demonstrated targets within 1e-6, for the gripper and the hand, relative_to chunk_start and
// previous; the recorded chunk sliced as it is does not (the bug re-basing fixes). The episode
// dataset re-bases its chunks and their statistics, and refuses a file without obs/robot_q.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "build_registry.hpp"
#include "vtla/core/error.hpp"
#include "vtla/data/chunk_frames.hpp"
#include "vtla/data/episode_dataset.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks {
namespace {

struct Errors {
  double position = 0, rotation = 0, effector = 0;
};

// Largest difference between the decoded commands and the targets, over the chunk.
Errors compare(const std::vector<EffectorCommand>& got, const std::vector<EffectorCommand>& want) {
  Errors e;
  for (size_t k = 0; k < want.size(); ++k) {
    e.position = std::max(e.position, (got[k].tool_pose.translation() - want[k].tool_pose.translation()).norm());
    e.rotation = std::max(e.rotation, (got[k].tool_pose.linear() - want[k].tool_pose.linear()).cwiseAbs().maxCoeff());
    e.effector = std::max(e.effector, (got[k].effector_q - want[k].effector_q).cwiseAbs().maxCoeff());
  }
  return e;
}

// One recorded expert episode of `task_file` with the effector's relative_to set to `frame`.
void check_task(const std::string& task_file, const std::string& object, const std::string& frame) {
  TaskConfig t = TaskConfig::load(std::string(VTLA_SOURCE_DIR) + "/configs/tasks/" + task_file);
  t.effector.set("relative_to", parse_yaml(frame));
  const auto eef = make_effector(t, test::registry());
  ASSERT_EQ(chunk_frame_name(chunk_frame(*eef)), frame);
  const auto env = make_env(t, eef, false);
  Episode ep;
  run_expert_episode(*env, object, 3, 4, {true, 3, 3}, &ep);
  const int64_t T = ep.length(), A = ep.actions.shape[1], Q = ep.robot_q.shape.at(1);
  ASSERT_GT(T, 120);
  const int64_t H = 16;
  double naive_error = 0;
  for (int64_t t0 : {int64_t{0}, T / 3, T / 2, T - H}) {
    Eigen::MatrixXd recorded(H, A);
    std::vector<RobotState> states;
    std::vector<EffectorCommand> targets;
    for (int64_t k = 0; k < H; ++k) {
      for (int64_t j = 0; j < A; ++j) recorded(k, j) = ep.actions.data[static_cast<size_t>((t0 + k) * A + j)];
      states.push_back(robot_state_from_q(*eef, ep.robot_q.data.data() + (t0 + k) * Q, Q));
      targets.push_back(eef->decode_poses(recorded.row(k), states.back()).at(0));  // what step k demonstrated
    }
    const Eigen::MatrixXd rebased = rebase_chunk(*eef, recorded, states);
    const Errors e = compare(eef->decode_poses(rebased, states[0]), targets);
    EXPECT_LT(e.position, 1e-6) << task_file << " " << frame << " chunk at " << t0;
    EXPECT_LT(e.rotation, 1e-6) << task_file << " " << frame << " chunk at " << t0;
    EXPECT_LT(e.effector, 1e-6) << task_file << " " << frame << " chunk at " << t0;
    naive_error = std::max(naive_error, compare(eef->decode_poses(recorded, states[0]), targets).position);
  }
  std::printf("%s, %s: the recorded chunks sliced as they are miss the targets by up to %.4f m\n", task_file.c_str(),
              frame.c_str(), naive_error);
  EXPECT_GT(naive_error, 1e-3);  // the frame matters: without re-basing the targets are wrong
}

TEST(ChunkFrames, GripperChunkStart) { check_task("pick_place_gripper.yaml", "can", "chunk_start"); }
TEST(ChunkFrames, GripperPrevious) { check_task("pick_place_gripper.yaml", "can", "previous"); }
TEST(ChunkFrames, HandChunkStart) { check_task("pick_place_hand.yaml", "coffee_bottle", "chunk_start"); }
TEST(ChunkFrames, HandPrevious) { check_task("pick_place_hand.yaml", "coffee_bottle", "previous"); }

TEST(ChunkFrames, DatasetRebasesItsChunks) {
  const TaskConfig t = TaskConfig::load(std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml");
  const auto eef = make_effector(t, test::registry());
  const auto env = make_env(t, eef, false);
  Episode ep;
  run_expert_episode(*env, "gum_tin", 5, 2, {true, 5, 3}, &ep);
  const std::string path = testing::TempDir() + "vtla_chunk_frames.h5";
  {
    EpisodeWriter w(path);
    w.append(ep);
    Episode bare = ep;
    bare.robot_q = FloatArray();  // a file recorded before obs/robot_q existed
    w.append(bare);
    w.finish();
  }
  EpisodeDatasetOptions opt;
  opt.horizon = 8;
  opt.load_images = false;
  opt.demos = {"demo_0"};
  opt.effector = eef;
  const EpisodeDataset ds(path, opt);
  const int64_t A = 10, T = ep.length();
  for (size_t i : {size_t{0}, size_t{40}, static_cast<size_t>(T - 3)}) {  // the last one is padded
    const EpisodeSample s = ds.get(i);
    Eigen::MatrixXd recorded(8, A);
    std::vector<RobotState> states;
    for (int64_t k = 0; k < 8; ++k) {
      const int64_t src = std::min<int64_t>(static_cast<int64_t>(i) + k, T - 1);
      for (int64_t j = 0; j < A; ++j) recorded(k, j) = ep.actions.data[static_cast<size_t>(src * A + j)];
      states.push_back(robot_state_from_q(*eef, ep.robot_q.row(src), 8));
    }
    const Eigen::MatrixXd want = rebase_chunk(*eef, recorded, states);
    for (int64_t k = 0; k < 8; ++k)
      for (int64_t j = 0; j < A; ++j) EXPECT_NEAR(s.actions.data[static_cast<size_t>(k * A + j)], want(k, j), 1e-6);
  }
  // Statistics cover every non-padded step of every re-based chunk.
  const NormStats st = ds.compute_stats();
  EXPECT_EQ(st.count, 8 * T - 28);  // T chunks of 8, less 7 + 6 + ... + 1 padded steps
  // Without the effector the chunk is the recorded actions; without robot_q re-basing is refused.
  opt.effector = nullptr;
  EXPECT_EQ(EpisodeDataset(path, opt).get(40).actions.data[0], ep.actions.data[40 * A]);
  opt.effector = eef;
  opt.demos = {"demo_1"};
  try {
    EpisodeDataset bad(path, opt);
    FAIL() << "a demo without obs/robot_q was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("demo_1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("obs/robot_q"), std::string::npos) << e.what();
  }
  std::remove(path.c_str());
}

TEST(ChunkFrames, BadInput) {
  const TaskConfig t = TaskConfig::load(std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml");
  const auto eef = make_effector(t, test::registry());
  const std::vector<float> q(8, 0.1f);
  EXPECT_THROW(robot_state_from_q(*eef, q.data(), 7), Error);
  const RobotState s = robot_state_from_q(*eef, q.data(), 8);
  EXPECT_THROW(rebase_chunk(*eef, Eigen::MatrixXd::Zero(2, 9), {s, s}), Error);  // 9 columns, not 10
  EXPECT_THROW(rebase_chunk(*eef, Eigen::MatrixXd::Zero(2, 10), {s}), Error);    // 1 state for 2 steps
  Eigen::MatrixXd nan = Eigen::MatrixXd::Zero(2, 10);
  nan(1, 3) = std::nan("");
  EXPECT_THROW(rebase_chunk(*eef, nan, {s, s}), Error);
}

}  // namespace
}  // namespace vtla::tasks
