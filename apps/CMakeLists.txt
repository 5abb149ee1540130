# The `vtla` command line: one subcommand per file, each a thin layer over the SDK.
file(GLOB VTLA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT VTLA_APP_SOURCES)
  return()
endif()
# cmd_datagen*.cpp, cmd_rollout.cpp and cmd_task.cpp drive the simulator: built with VTLA_WITH_SIM only.
if(NOT VTLA_WITH_SIM)
  list(FILTER VTLA_APP_SOURCES EXCLUDE REGEX "/cmd_(datagen.*|rollout|task)\\.cpp$")
endif()
add_executable(vtla_cli ${VTLA_APP_SOURCES})
if(VTLA_WITH_SIM)
  target_compile_definitions(vtla_cli PRIVATE VTLA_WITH_SIM)
endif()
set_target_properties(vtla_cli PROPERTIES OUTPUT_NAME vtla
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(vtla_cli PRIVATE vtla::vtla CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS vtla_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
