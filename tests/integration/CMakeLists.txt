# End-to-end: the `vtla` command line, and the installed SDK used by the out-of-tree examples.
add_test(NAME cli.verbs COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_cli.sh $<TARGET_FILE:vtla_cli>
  ${PROJECT_SOURCE_DIR} ${VTLA_FIXTURES_DIR})
# Each verb loads LibTorch (seconds on a loaded 2-core machine): the limit is generous.
set_tests_properties(cli.verbs PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE" TIMEOUT 900)

add_test(NAME install.examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_install_and_examples.sh
  ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install_check)
set_tests_properties(install.examples PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE" TIMEOUT 900)

# vtla serve driven by an openpi-style Python client (Debian's python3-websockets + msgpack):
# parity with vtla act, the handshake, a small load and malformed clients mixed with good ones.
# bench/serve_load.sh runs the same script at 64 clients x 100 requests.
add_test(NAME serve.openpi_client COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve_openpi_client.py
  $<TARGET_FILE:vtla_cli> ${PROJECT_SOURCE_DIR}/configs/variants/omnivtla.yaml ${CMAKE_CURRENT_BINARY_DIR}/serve_client)
set_tests_properties(serve.openpi_client PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE"
  TIMEOUT 600 SKIP_RETURN_CODE 77)
# The same against a trained checkpoint with norm stats (replies unnormalised into robot units).
add_test(NAME serve.openpi_client.checkpoint COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/serve_openpi_client.py
  $<TARGET_FILE:vtla_cli> ${PROJECT_SOURCE_DIR}/models/vla_pi0_tiny_pick_place_gripper ${CMAKE_CURRENT_BINARY_DIR}/serve_client_ckpt
  --clients 2 --requests 3)
set_tests_properties(serve.openpi_client.checkpoint PROPERTIES ENVIRONMENT "VTLA_PLUGIN_PATH=;OMP_WAIT_POLICY=PASSIVE"
  TIMEOUT 600 SKIP_RETURN_CODE 77)
