# vtla_nn: the LibTorch building blocks the neural plugins share (parameter creation that works on
# the meta device, seeded initialisation, Linear/LayerNorm/RMSNorm/Conv/Embedding, attention,
# pi0 block masks, RoPE, activations). A static library compiled into each plugin: plugins export
# nothing but their entry point, so there is no shared copy to version.
add_library(vtla_nn STATIC
  src/param_factory.cpp src/layers.cpp src/attention.cpp src/activations.cpp src/gemma.cpp
  src/init_weights.cpp src/attention_plan.cpp)
add_library(vtla::nn ALIAS vtla_nn)
target_include_directories(vtla_nn PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(vtla_nn PUBLIC vtla::core)
set_target_properties(vtla_nn PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
