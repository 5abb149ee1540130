# encoder.text (see README.md): SentencePiece prompt tokens + embedding table. SentencePiece is
# Debian's libsentencepiece-dev (pkg-config, or find_library as a fallback). It is linked only into
# the shim vtla_text_spm.so, which the plugin dlopens with RTLD_DEEPBIND (spm_shim.cpp says why);
# the shim's name does not match the registry's libvtla_*.so pattern, so it is never taken for a plugin.
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SENTENCEPIECE QUIET IMPORTED_TARGET GLOBAL sentencepiece)
endif()
if(TARGET PkgConfig::SENTENCEPIECE)
  set(VTLA_SENTENCEPIECE PkgConfig::SENTENCEPIECE CACHE INTERNAL "")
else()
  find_library(VTLA_SENTENCEPIECE_LIB sentencepiece REQUIRED)
  find_library(VTLA_SENTENCEPIECE_TRAIN_LIB sentencepiece_train REQUIRED)
  set(VTLA_SENTENCEPIECE ${VTLA_SENTENCEPIECE_LIB} ${VTLA_SENTENCEPIECE_TRAIN_LIB} CACHE INTERNAL "")
endif()
vtla_add_plugin(text SOURCES text_encoder.cpp text_tower.cpp prompt_tokenizer.cpp LINK vtla::nn ${CMAKE_DL_LIBS})

add_library(vtla_text_spm MODULE spm_shim.cpp)
target_link_libraries(vtla_text_spm PRIVATE ${VTLA_SENTENCEPIECE})
get_target_property(vtla_text_dir vtla_plugin_text LIBRARY_OUTPUT_DIRECTORY)
set_target_properties(vtla_text_spm PROPERTIES PREFIX "" OUTPUT_NAME vtla_text_spm
  CXX_VISIBILITY_PRESET hidden LIBRARY_OUTPUT_DIRECTORY ${vtla_text_dir})
add_dependencies(vtla_plugin_text vtla_text_spm)
if(DEFINED VTLA_PLUGIN_INSTALL_DIR)
  install(TARGETS vtla_text_spm LIBRARY DESTINATION ${VTLA_PLUGIN_INSTALL_DIR})
else()
  install(TARGETS vtla_text_spm LIBRARY DESTINATION lib/vtla/plugins)
endif()
