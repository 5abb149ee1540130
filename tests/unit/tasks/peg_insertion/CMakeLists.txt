# peg_insertion: clearances from the compiled geometry, the walls under load, task-file errors,
# a seeded expert insertion, the wrist-camera occlusion rule.
vtla_add_test(test_tasks_peg_insertion SOURCES test_peg_insertion.cpp LINK vtla::vtla mujoco::mujoco)
add_dependencies(test_tasks_peg_insertion vtla_plugin_parallel_gripper)
