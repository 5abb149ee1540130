# An out-of-tree tactile encoder plugin, built against the *installed* SDK:
#   cmake -S examples/tactile_encoder_plugin -B build-example -DCMAKE_PREFIX_PATH=<sdk prefix>
#   cmake --build build-example
#   VTLA_PLUGIN_PATH=build-example/lib/vtla/plugins vtla plugins
#   VTLA_PLUGIN_PATH=build-example/lib/vtla/plugins vtla act build-example/omnivtla_taxel_mlp.yaml --random-init ...
cmake_minimum_required(VERSION 3.18)
project(taxel_mlp_plugin LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(Vtla REQUIRED)
vtla_add_plugin(taxel_mlp SOURCES taxel_mlp.cpp LINK vtla::nn)
# The variant that composes the plugin: based on the installed SDK's configs (VTLA_CONFIG_DIR).
configure_file(omnivtla_taxel_mlp.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/omnivtla_taxel_mlp.yaml @ONLY)
