# pick_place_gripper: the task file and its errors, a scripted-expert episode that succeeds for a
# fixed seed, `vtla datagen demos --n 2` read back by the episode reader, and a steady tactile
# picture while a can and a box are held still, and DART-style action noise (the wrapper and
# `datagen demos --action-noise`).
vtla_add_test(test_tasks_pick_place SOURCES test_pick_place.cpp test_tactile_hold.cpp test_action_noise.cpp LINK vtla::vtla)
add_dependencies(test_tasks_pick_place vtla_cli vtla_plugin_parallel_gripper)
