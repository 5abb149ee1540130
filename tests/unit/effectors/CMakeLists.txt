# The shared pose-action math (core) and both arm end-effector plugins, loaded from the build's
# plugin directory through the registry.
vtla_add_test(test_effectors SOURCES test_pose_action.cpp test_effectors.cpp)
add_dependencies(test_effectors vtla_plugin_parallel_gripper vtla_plugin_dexterous_hand)
