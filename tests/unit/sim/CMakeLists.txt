# Simulator infrastructure (built with VTLA_WITH_SIM): scene loading and its errors, taxel sensing
# from contacts (resting weight, sliding shear, the kernel's conservation), headless EGL rendering.
# MuJoCo is linked directly only to exercise its error/warning hooks.
vtla_add_test(test_sim SOURCES test_scene.cpp test_taxels.cpp test_render.cpp test_mesh.cpp test_scene_builder.cpp
  LINK vtla::vtla mujoco::mujoco)

# Synthetic ObjTac: the object table, label-following physics, the touch process, and
# `vtla datagen objtac --scale 0.02` end to end (read back, synchronised, linear probe).
vtla_add_test(test_sim_objtac SOURCES test_sim_objtac.cpp LINK vtla::vtla)
add_dependencies(test_sim_objtac vtla_cli)

# The manipulation benchmark: pick_place_gripper's config and errors, a scripted-expert episode
# that succeeds for a fixed seed, and `vtla datagen demos --n 2` read back by the episode reader.
vtla_add_test(test_sim_bench SOURCES test_sim_bench.cpp LINK vtla::vtla)
add_dependencies(test_sim_bench vtla_cli vtla_plugin_parallel_gripper)

# pick_place_hand: the task file, 25-D actions / state and 11 pads, a wrong-width action error,
# a seeded scripted-expert episode that succeeds and records its tactile group.
vtla_add_test(test_sim_hand SOURCES test_sim_hand.cpp LINK vtla::vtla)
add_dependencies(test_sim_hand vtla_plugin_dexterous_hand)

# Rollout infrastructure: the worker pool (plan order, equal to a sequential run, recorded
# failures), episode videos / plots / tactile strips (OpenCV reads the MP4 back), the learned-policy
# controller (tiny OmniVTLA at random init) and `vtla rollout` end to end.
vtla_add_test(test_sim_rollout SOURCES test_sim_rollout.cpp LINK vtla::vtla ${OpenCV_LIBS})
target_include_directories(test_sim_rollout PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_sim_rollout vtla_cli vtla_plugin_parallel_gripper vtla_plugin_dexterous_hand vtla_plugin_vit
  vtla_plugin_text vtla_plugin_dual vtla_plugin_prefix_transformer vtla_plugin_flow_matching)

# pick_place_soft: the task file, the composite soft body (particle count, at rest, squeezed by
# the expert's grip), a seeded expert episode per object, `vtla datagen demos --objects` read back,
# and soft: errors naming the key.
vtla_add_test(test_sim_soft SOURCES test_sim_soft.cpp LINK vtla::vtla)
add_dependencies(test_sim_soft vtla_cli vtla_plugin_parallel_gripper)

# peg_insertion: clearances from the compiled geometry, the walls under load, task-file errors,
# a seeded expert insertion, the wrist-camera occlusion rule.
vtla_add_test(test_sim_peg SOURCES test_sim_peg.cpp LINK vtla::vtla mujoco::mujoco)
add_dependencies(test_sim_peg vtla_plugin_parallel_gripper)
