# The Policy over the real plugins (test_policy.cpp) and tactile input forms (test_tactile_forms.cpp)
# with a probe encoder plugin, built into a directory of its own so that only the tests that scan it
# see it: <build>/lib/vtla/test_plugins (tests/support/tactile_probe.hpp; tasks/common uses it too).
set(VTLA_TEST_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/vtla/test_plugins)
vtla_add_plugin(test_tactile_probe SOURCES tactile_probe_plugin.cpp LINK vtla::nn OUTPUT_DIR ${VTLA_TEST_PLUGIN_DIR} NO_INSTALL)

vtla_add_test(test_policy SOURCES test_policy.cpp test_tactile_forms.cpp test_policy_history.cpp LINK vtla::vtla)
target_link_libraries(test_policy PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(test_policy vtla_plugin_test_tactile_probe)
# 100 AdamW steps for each of the paper's variants: the slowest test, give it room.
set_tests_properties(test_policy PROPERTIES TIMEOUT 1200)

# analytic_flops against a hand count, the matmuls a real tiny act() dispatches and the paper-scale pi0.
vtla_add_test(test_flops SOURCES test_flops.cpp LINK vtla::vtla)

# set_threads / threading_info and act()'s stage timings.
vtla_add_test(test_threading SOURCES test_threading.cpp LINK vtla::vtla)
