# vtla serve: the msgpack-numpy codec (test_wire.cpp), requests -> observations -> replies over a
# tiny policy (test_policy_service.cpp) and the Beast server with a WebSocket test client
# (test_policy_server.cpp, tests/support/ws_client.hpp). The openpi-style Python client: tests/integration.
vtla_add_test(test_serve SOURCES test_wire.cpp test_policy_service.cpp test_policy_server.cpp
  LINK vtla::vtla Boost::headers msgpackc-cxx Threads::Threads)
