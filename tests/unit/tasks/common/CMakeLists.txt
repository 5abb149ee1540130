# The task framework (kind table, command steps, per-step observations) and the rollout
# infrastructure: the worker pool (plan order, equal to a sequential run, recorded
# failures), episode videos / plots / tactile strips (OpenCV reads the MP4 back), the learned-policy
# controller (tiny OmniVTLA at random init), `vtla rollout` end to end, and action chunks re-based
# into the effector's decoding frame on recorded demonstrations, and the real-time control loop on the
# task (TaskRobot, LoopController, `vtla rollout --control-loop`); commands stay inside the limits with a
# policy whose action head is scaled to extreme outputs or holds a NaN weight.
vtla_add_test(test_tasks_common SOURCES test_rollout.cpp test_framework.cpp test_chunk_frames.cpp
  test_control_loop_task.cpp test_extreme_policy.cpp LINK vtla::vtla ${OpenCV_LIBS})
target_include_directories(test_tasks_common PRIVATE ${OpenCV_INCLUDE_DIRS})
add_dependencies(test_tasks_common vtla_cli vtla_plugin_parallel_gripper vtla_plugin_dexterous_hand vtla_plugin_vit
  vtla_plugin_text vtla_plugin_dual vtla_plugin_prefix_transformer vtla_plugin_flow_matching)
# The tactile-forms rollout test drives a policy with the probe encoder of tests/unit/policy.
add_dependencies(test_tasks_common vtla_plugin_test_tactile_probe)
target_link_libraries(test_tasks_common PRIVATE ${CMAKE_DL_LIBS})
