# The `vtla` command line: one subcommand per file, each a thin layer over the SDK.
file(GLOB VTLA_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT VTLA_APP_SOURCES)
  return()
endif()
add_executable(vtla_cli ${VTLA_APP_SOURCES})
set_target_properties(vtla_cli PROPERTIES OUTPUT_NAME vtla
  BUILD_RPATH "${CMAKE_BINARY_DIR}/lib" INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
target_link_libraries(vtla_cli PRIVATE vtla::vtla CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS vtla_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
