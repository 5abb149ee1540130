# End-to-end: the `vtla` command line, and the installed SDK used by the out-of-tree examples.
add_test(NAME cli.verbs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:vtla_cli>
  ${PROJECT_SOURCE_DIR} ${VTLA_FIXTURES_DIR})
# Each verb loads LibTorch (seconds on a loaded 2-core machine): the limit is generous.
set_tests_properties(cli.verbs PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE" TIMEOUT 900)

add_test(NAME install.examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install_and_examples.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_check)
set_tests_properties(install.examples PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE" TIMEOUT 900)
