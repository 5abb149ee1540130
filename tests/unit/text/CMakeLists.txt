# encoder.text through the plugin. SentencePiece reference results (training a tiny model on the
# fly, the processor's own encode) come from spm_tool, a separate process without LibTorch (see
# spm_tool.cpp for why).
add_executable(spm_tool spm_tool.cpp)
target_link_libraries(spm_tool PRIVATE ${VTLA_SENTENCEPIECE})
vtla_add_test(test_text_encoder SOURCES test_text_encoder.cpp test_text_tower.cpp)
target_compile_definitions(test_text_encoder PRIVATE VTLA_SPM_TOOL="$<TARGET_FILE:spm_tool>")
add_dependencies(test_text_encoder vtla_plugin_text spm_tool)
