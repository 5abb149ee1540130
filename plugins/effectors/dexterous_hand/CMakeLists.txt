# end_effector.dexterous_hand (see README.md). The arm-effector code shared with the parallel
# gripper is compiled into each plugin: plugins export nothing but their entry point.
vtla_add_plugin(dexterous_hand SOURCES dexterous_hand.cpp ../common/arm_effector.cpp)
