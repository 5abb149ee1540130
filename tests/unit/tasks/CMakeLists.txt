# The manipulation tasks (built with VTLA_WITH_SIM): common/ tests the task framework (pool, media,
# the learned-policy controller, `vtla rollout`); one folder per task kind tests its env and expert.
foreach(dir common pick_place pick_place_soft pick_place_hand peg_insertion)
  add_subdirectory(${dir})
endforeach()
