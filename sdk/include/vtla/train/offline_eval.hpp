#pragma once
// Offline validation of a trained policy (`vtla eval offline`): the paper's offline MSE between the
// chunks a policy predicts on recorded frames and the chunks the demonstrations hold there.
//
// For every evaluated frame t of a demo the policy sees the recorded observation and predicts a
// chunk of H actions; the demonstrated chunk is the recorded actions t..t+H-1 re-based into the
// frame the policy decodes in (chunk_frames.hpp), so both are in the robot's units (10-D for the
// gripper, 25-D for the hand). Chunk steps past the end of a demo are padding and not scored. Both
// chunks are also decoded from the recorded state into absolute tool positions and gripper widths,
// which is what the trajectory figure shows and the position error measures.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla {
class Policy;
}

namespace vtla::train {

struct VTLA_API OfflineEvalOptions {
  std::vector<std::string> data;  // episode files (held-out demonstrations)
  int64_t stride = 5;             // evaluate frames 0, stride, 2*stride, ... of every demo
  int64_t max_demos = 0;          // per file, the first ones; 0 = all
  int64_t batch = 32;             // frames per forward pass
  int flow_steps = 0;             // 0 = the head's default
  uint64_t seed = 0;              // sampling noise, per frame from (seed, demo, t)
};

// Scores of one object's chunks (or of all of them: object "all").
struct VTLA_API OfflineScore {
  std::string object;
  int64_t demos = 0, chunks = 0, steps = 0;  // steps: scored (non-padded) chunk steps
  double mse = 0;           // mean over scored steps and every action dim, robot units
  double mse_normalised = 0;  // the same on z-scored actions (each dim weighted alike)
  double mse_first = 0;     // step 0 of every chunk only (what executes first), robot units
  double position_mm = 0;   // mean distance between predicted and demonstrated tool positions
  double gripper_mm = 0;    // mean |width difference| (0 for hands)
};

// One demo's absolute trajectories for the figure: demonstrated targets at every step, and the
// predicted chunk starting at each evaluated frame.
struct VTLA_API OfflineTrajectory {
  std::string file, demo, object;
  std::vector<std::array<double, 4>> demonstrated;  // per step: x, y, z [m], gripper width [m]
  struct Chunk {
    int64_t t = 0;
    std::vector<std::array<double, 4>> predicted;  // per non-padded chunk step
  };
  std::vector<Chunk> chunks;
};

struct VTLA_API OfflineEvalResult {
  std::vector<OfflineScore> objects;  // sorted by object id, then "all"
  std::vector<std::string> dim_names;
  std::vector<double> dim_mse;        // per action dim, robot units
  std::vector<OfflineTrajectory> trajectories;  // the first demo of every object
  int64_t horizon = 0;
};

// Runs the policy on every evaluated frame (inference mode; the policy is put in eval mode). Errors
// name the file when its demos do not fit the policy (keys, shapes, action dim) or hold no
// robot_q to re-base with.
VTLA_API OfflineEvalResult evaluate_offline(Policy& policy, const OfflineEvalOptions& options,
                                            const std::function<void(size_t done, size_t total)>& on_progress = {});

// The per-object table (Markdown) and the per-dim MSE table.
VTLA_API std::string offline_markdown(const OfflineEvalResult& result, const std::string& title);
// The per-object rows as CSV (object,demos,chunks,steps,mse,mse_normalised,mse_first,position_mm,gripper_mm).
VTLA_API std::string offline_csv(const OfflineEvalResult& result);
// Predicted vs demonstrated X/Y/Z and gripper of one trajectory, as a PNG file (written atomically).
VTLA_API void write_offline_plot(const OfflineTrajectory& trajectory, const std::string& png_path);

}  // namespace vtla::train
