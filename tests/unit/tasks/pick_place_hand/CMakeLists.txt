# pick_place_hand: the task file, 25-D actions / state and 11 pads, a wrong-width action error,
# a seeded scripted-expert episode that succeeds and records its tactile group.
vtla_add_test(test_tasks_pick_place_hand SOURCES test_pick_place_hand.cpp LINK vtla::vtla)
add_dependencies(test_tasks_pick_place_hand vtla_plugin_dexterous_hand)
