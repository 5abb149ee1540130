#pragma once
// The OmniVTLA SDK, one include: the core (interfaces, plugin registry, config, safetensors,
// kinematics), the facade (composition and inspection) and deployment.
#include "vtla/core/action_head.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/kinematics.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/rotation6d.hpp"
#include "vtla/core/version.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/policy/flops.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
// Data formats (docs/data.md): episode HDF5, the training dataset, normalisation stats, ObjTac.
#include "vtla/data/episode_dataset.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/data/norm_stats.hpp"
#include "vtla/objtac/format.hpp"
#include "vtla/objtac/sensors.hpp"
// Deployment (docs/deploy.md): the control loop, and the policy server behind `vtla serve`.
#include "vtla/serve/control_loop.hpp"
#include "vtla/serve/key_map.hpp"
#include "vtla/serve/policy_server.hpp"
#include "vtla/serve/policy_service.hpp"
