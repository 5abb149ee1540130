# Fault injection: every writer that claims an atomic replace is SIGKILLed at seeded random points
# inside its write (50 kills each), and its target is read back with the SDK's own loaders: the
# previous version intact or the new one complete, never a torn, mixed or lost one, and never a
# partial copy offered by a listing; a write after the kills succeeds over what they left behind.
# VTLA_FAULTS_REPORT=<file> writes the outcome table (Markdown); VTLA_FAULTS_KILLS=<n> kills more.
vtla_add_test(test_faults SOURCES kill_campaign.cpp test_text_faults.cpp test_data_faults.cpp test_policy_faults.cpp
  LINK vtla::vtla ${OpenCV_LIBS})
target_include_directories(test_faults PRIVATE ${OpenCV_INCLUDE_DIRS})
if(VTLA_WITH_SIM)
  target_compile_definitions(test_faults PRIVATE VTLA_FAULTS_MEDIA=1)
endif()
add_dependencies(test_faults vtla_plugin_parallel_gripper vtla_plugin_vit vtla_plugin_text vtla_plugin_prefix_transformer
  vtla_plugin_flow_matching)
