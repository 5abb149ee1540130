# Representation learning: the MAE pieces (patches, masking, sin-cos positions, decoder, loss),
# zero-shot retrieval, the pretrained-tower loading rule (adapters, wrong architectures) and the
# stage run's metrics columns; the stages end to end on tiny generated data (simulator builds).
vtla_add_test(test_pretrain SOURCES test_mae.cpp test_pretrained_weights.cpp LINK vtla::vtla)
add_dependencies(test_pretrain vtla_plugin_vit vtla_plugin_dual)
if(VTLA_WITH_SIM)
  vtla_add_test(test_pretrain_stages SOURCES test_stages.cpp LINK vtla::vtla)
  target_compile_definitions(test_pretrain_stages PRIVATE VTLA_CLI="$<TARGET_FILE:vtla_cli>")
  add_dependencies(test_pretrain_stages vtla_cli vtla_plugin_vit vtla_plugin_text vtla_plugin_dual vtla_plugin_parallel_gripper
    vtla_plugin_prefix_transformer vtla_plugin_flow_matching)
endif()
