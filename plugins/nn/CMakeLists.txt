# vtla_nn (vtla::nn): the LibTorch building blocks the neural plugins share (parameter creation that
# works on the meta device, seeded initialisation, Linear/LayerNorm/RMSNorm/Conv/Embedding,
# attention, pi0 block masks, RoPE, activations). A static, position-independent library compiled
# into each plugin: plugins export nothing but their entry point, so there is no shared copy to
# version. Installed and exported with the SDK's CMake package, so out-of-tree plugins link it the
# same way: find_package(Vtla) + vtla_add_plugin(<name> SOURCES ... LINK vtla::nn).
add_library(vtla_nn STATIC
  src/param_factory.cpp src/layers.cpp src/attention.cpp src/activations.cpp src/gemma.cpp
  src/init_weights.cpp src/attention_plan.cpp src/transformer_block.cpp)
add_library(vtla::nn ALIAS vtla_nn)
target_include_directories(vtla_nn PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# LibTorch comes through vtla::core's public link (the package's find_dependency(Torch) resolves it).
target_link_libraries(vtla_nn PUBLIC vtla::core)
set_target_properties(vtla_nn PROPERTIES EXPORT_NAME nn OUTPUT_NAME vtla_nn POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
install(TARGETS vtla_nn EXPORT VtlaTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
