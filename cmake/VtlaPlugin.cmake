# vtla_add_plugin(<name> SOURCES <src>... [LINK <targets>...] [OUTPUT_DIR <dir>] [NO_INSTALL])
#
# Builds one OmniVTLA plugin as a MODULE library `libvtla_<name>.so`, identically in the SDK's own
# tree and in a third party's project that did `find_package(Vtla)`:
#   - links vtla::core (interfaces, plugin ABI, config, safetensors),
#   - hidden visibility (only the extern "C" entry is exported, via VTLA_PLUGIN_EXPORT),
#   - lands in the plugin directory the loader searches (<build>/lib/vtla/plugins by default),
#   - installs to <prefix>/lib/vtla/plugins.
if(COMMAND vtla_add_plugin)
  return()
endif()

function(vtla_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "OUTPUT_DIR" "SOURCES;LINK" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "vtla_add_plugin(${name}): SOURCES is required")
  endif()
  set(target vtla_plugin_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  target_link_libraries(${target} PRIVATE vtla::core ${ARG_LINK})
  target_compile_features(${target} PRIVATE cxx_std_17)
  if(ARG_OUTPUT_DIR)
    set(out ${ARG_OUTPUT_DIR})
  elseif(DEFINED VTLA_PLUGIN_OUTPUT_DIR)
    set(out ${VTLA_PLUGIN_OUTPUT_DIR})
  else()
    set(out ${CMAKE_BINARY_DIR}/lib/vtla/plugins)
  endif()
  set_target_properties(${target} PROPERTIES
    OUTPUT_NAME vtla_${name}
    PREFIX lib
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${out}
    # Plugins find libvtla_core (and LibTorch) next to the SDK, in the build tree or installed.
    BUILD_RPATH "${out}/../..;${TORCH_INSTALL_PREFIX}/lib"
    INSTALL_RPATH "$ORIGIN/../..")
  if(NOT ARG_NO_INSTALL)
    if(DEFINED VTLA_PLUGIN_INSTALL_DIR)
      set(dest ${VTLA_PLUGIN_INSTALL_DIR})
    else()
      set(dest lib/vtla/plugins)
    endif()
    install(TARGETS ${target} LIBRARY DESTINATION ${dest})
  endif()
endfunction()
