# Kinematics: 6D rotations, URDF parsing (the robots in configs/robots), FK, Jacobian, IK, limits.
vtla_add_test(test_kinematics SOURCES test_rotation6d.cpp test_kinematics.cpp)
