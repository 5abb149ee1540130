# pi0 backbone + action expert against the plain-torch twin (tests/parity/twins/pi0.py); fixtures
# from make_fixtures.py in tests/fixtures/parity/pi0/.
vtla_add_test(test_pi0_parity SOURCES test_pi0_parity.cpp LINK vtla_flow_matching_impl)
add_dependencies(test_pi0_parity vtla_plugin_prefix_transformer vtla_plugin_flow_matching)
