# The shared pose-action math (core) and both arm end-effector plugins, loaded from the build's
# plugin directory through the registry.
vtla_add_test(test_effectors SOURCES test_pose_action.cpp test_effectors.cpp)
add_dependencies(test_effectors vtla_plugin_parallel_gripper vtla_plugin_dexterous_hand)
# Limits hold for any action: the seeded property test (VTLA_ACTION_LIMITS_N sets the number of
# actions: 2 x 10^5 by default, ~3.5 s; 10^6 for the full campaign, ~17 s), the default workspace's reachability, and
# tool_pose = FK(arm_q) when IK fails.
vtla_add_test(test_effectors_limits SOURCES test_effector_limits.cpp)
add_dependencies(test_effectors_limits vtla_plugin_parallel_gripper vtla_plugin_dexterous_hand)
