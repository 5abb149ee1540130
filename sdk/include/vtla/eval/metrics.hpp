#pragma once
// Benchmark metrics (docs/tasks.md, "Metrics"): per-episode numbers computed from a recorded
// trajectory, and the per-object summary (mean and 95% confidence interval). Pure C++, no
// simulator: usable on any trajectory, real or simulated.
#include <array>
#include <string>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::eval {

// What an episode left behind, one entry per control step.
struct VTLA_API Trajectory {
  double dt = 1.0 / 30.0;                         // control period [s]
  std::vector<std::array<double, 3>> eef_pos;     // TCP position [m] after each step
  std::vector<double> gripper_action;             // the gripper column of each executed action [m]
  std::vector<double> gripper_width;              // measured opening after each step [m]
};

// End-effector smoothness: the RMS deviation of the TCP acceleration from its episode mean,
//   a_t = (p_{t+1} - 2 p_t + p_{t-1}) / dt^2,  t = 1 .. T-2
//   eef_smoothness = sqrt( 1/(T-2) * sum_t |a_t - mean(a)|^2 )        [m/s^2], lower is smoother.
// 0 for fewer than 3 positions.
VTLA_API double eef_smoothness(const std::vector<std::array<double, 3>>& pos, double dt);
// Gripper smoothness: mean absolute change of the gripper action, 1/(T-1) sum_t |g_t - g_{t-1}| [m].
// 0 for fewer than 2 actions.
VTLA_API double gripper_smoothness(const std::vector<double>& gripper_action);

struct VTLA_API EpisodeMetrics {
  int episode = 0;
  std::string object;
  bool success = false;
  int completion_steps = 0;        // control steps until success, or the steps run when it failed
  double eef_smoothness = 0.0;
  double gripper_smoothness = 0.0;
  double max_gripper_width = 0.0;  // largest measured opening [m]
  std::string failure;             // why it failed ("" on success): timeout, diverged: ..., ...
  int retries = 0;                 // grasp retries (scripted expert; 0 for other policies)
  // How far the effector closed from its widest opening so far, at most [m]: the paper's soft-
  // object "Max Gripper Width" (lower = gentler, less deformation; docs/tasks.md, "Metrics").
  double max_gripper_closure = 0.0;
};

// max_t ( max_{s<=t} w_s - w_t ) over the measured openings w: the largest closing travel. 0 for
// an empty or never-closing trace.
VTLA_API double max_closure(const std::vector<double>& gripper_width);

// Fills the trajectory-derived fields (smoothness, max width); the caller sets the rest.
VTLA_API void fill_trajectory_metrics(const Trajectory& traj, EpisodeMetrics& m);

// Mean and 95% confidence half-width (normal approximation: 1.96 s / sqrt(n), s the sample
// standard deviation; 0 for n < 2).
struct VTLA_API MeanCi {
  double mean = 0.0, half_width = 0.0;
  int n = 0;
};
VTLA_API MeanCi mean_ci(const std::vector<double>& values);

// metrics.csv: the header `episode,object,success,completion_steps,eef_smoothness,
// gripper_smoothness,max_gripper_width,failure,retries,max_gripper_closure`, one row per episode.
VTLA_API std::string metrics_csv(const std::vector<EpisodeMetrics>& rows);
// summary.md: one table row per object (in first-seen order) and an "all" row, each metric as
// mean ± 95% CI half-width; success rate in percent.
VTLA_API std::string summary_markdown(const std::vector<EpisodeMetrics>& rows, const std::string& title);
// Writes text to path atomically (temp file in the same directory, fsync, rename). Error naming it.
VTLA_API void write_text_atomic(const std::string& path, const std::string& text);

}  // namespace vtla::eval
