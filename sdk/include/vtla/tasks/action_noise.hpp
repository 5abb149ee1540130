#pragma once
// Noise injected into a controller's executed actions while its clean actions are the ones
// recorded (DART, Laskey et al. 2017). Demonstrations then visit states beside the expert's path
// and label them with the expert's correction back to it: what a cloned policy needs to recover
// from its own drift, which clean demonstrations never show. No MuJoCo in this header.
#include <memory>

#include "vtla/tasks/task.hpp"

namespace vtla::tasks {

struct VTLA_API ActionNoise {
  // Stationary standard deviation [m] of the offset added to each axis of the commanded TCP
  // position (the actions' dx, dy, dz columns, in the arm's root frame). 0 turns the noise off.
  double position_std = 0.0;
  // Control steps over which the offset decorrelates: an Ornstein-Uhlenbeck process with this time
  // constant, so the arm drifts off and is pulled back rather than shaking at the control rate.
  double correlation_steps = 10.0;
};

// `inner` with its executed actions perturbed. The ControlStep's action stays inner's clean one
// (the label run_episode records); its command is the perturbed action decoded against the
// measured state. The noise is seeded by reset()'s episode seed, so a plan gives the same episodes
// with any number of workers. Error when the options are out of range or the effector's first
// three action columns are not dx, dy, dz.
VTLA_API std::unique_ptr<Controller> with_action_noise(std::unique_ptr<Controller> inner, ActionNoise noise);

}  // namespace vtla::tasks
