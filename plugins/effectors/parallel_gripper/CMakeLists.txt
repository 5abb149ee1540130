# end_effector.parallel_gripper (see README.md). The arm-effector code shared with the dexterous
# hand is compiled into each plugin: plugins export nothing but their entry point.
vtla_add_plugin(parallel_gripper SOURCES parallel_gripper.cpp ../common/arm_effector.cpp)
