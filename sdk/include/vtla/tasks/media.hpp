#pragma once
// Pictures of benchmark episodes (docs/tasks.md, "Commands"), as an EpisodeRecorder
// for run_pool (or an on_step hook of run_episode): an MP4 of both cameras side by side with the
// tactile image as an inset, a PNG of the TCP's X, Y, Z and the gripper action over time (the
// paper's trajectory figure), and a PNG strip of tactile images over the episode. Every file is
// written atomically (temp file + rename). Built with VTLA_WITH_SIM.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vtla/tasks/pool.hpp"
#include "vtla/export.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tasks {

struct VTLA_API MediaOptions {
  std::string video;          // .mp4 path ("" = none); needs an environment that renders (EGL)
  std::string plot;           // .png path of the trajectory plot ("" = none)
  std::string tactile_strip;  // .png path of the tactile strip ("" = none)
  int strip_frames = 12;      // tactile images in the strip, evenly spaced over the episode
  int video_height = 256;     // camera views are scaled up (nearest) to at least this height
  std::string title;          // first line of the plot and the video's caption bar (e.g. "episode 3: can")
};

// What a trajectory plot shows, one entry per executed step.
struct VTLA_API TrajectorySeries {
  std::vector<std::array<double, 3>> tcp;  // TCP position [m], the arm's root frame
  std::vector<double> gripper_action;      // the action's effector column(s) (mean for a hand) [m | rad]
  std::vector<double> gripper_width;       // measured opening [m]
  bool hand = false;                       // the effector columns are hand joints (labels)
};

// The plot as an RGB image (width x height): two panels sharing the step axis, X/Y/Z above and the
// gripper action with the measured width below, axes with ticks and labels, a legend each.
VTLA_API tactile::Image trajectory_plot(const TrajectorySeries& series, const std::string& title, int width = 900,
                                        int height = 640);
// One video frame: base | wrist, each scaled by `scale` (nearest), the tactile image (Fz colormap)
// inset in the wrist view's lower right, and a caption bar on top.
VTLA_API tactile::Image video_frame(const TaskObservation& obs, const tactile::Image& tactile_rgb, int scale,
                                    const std::string& caption);
// Encodes an RGB image as PNG bytes (OpenCV); Error naming `what` on failure.
VTLA_API std::string encode_png(const tactile::Image& rgb, const std::string& what);

// An EpisodeRecorder writing the files `options` names for one episode of `task`. Error when the
// task's tactile layout cannot be read.
VTLA_API std::unique_ptr<EpisodeRecorder> make_episode_media(const TaskConfig& task, MediaOptions options);

}  // namespace vtla::tasks
