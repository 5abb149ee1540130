# pick_place_soft: the task file, the composite soft body (particle count, at rest, squeezed by
# the expert's grip), a seeded expert episode per object, `vtla datagen demos --objects` read back,
# and soft: errors naming the key.
vtla_add_test(test_tasks_pick_place_soft SOURCES test_pick_place_soft.cpp LINK vtla::vtla)
add_dependencies(test_tasks_pick_place_soft vtla_cli vtla_plugin_parallel_gripper)
