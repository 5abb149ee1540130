# Training: the recipe (`train:` blocks, the scales' presets, their errors), the learning-rate
# schedule against openpi's / optax's warmup-cosine formula, parameter groups and frozen prefixes
# on a tiny policy, an AdamW step against its written-out update, clipping and the weight EMA; the
# split by episode, the batch sampler (resume, rank slices) and camera augmentation.
vtla_add_test(test_train SOURCES test_recipe.cpp test_optimizer.cpp test_data_pipeline.cpp LINK vtla::vtla)
add_dependencies(test_train vtla_plugin_parallel_gripper vtla_plugin_vit vtla_plugin_text vtla_plugin_prefix_transformer
  vtla_plugin_flow_matching)
# The trainer end to end on `vtla datagen demos` output (rendered cameras: simulator builds only):
# exact resume, checkpoints as policies, bad input.
if(VTLA_WITH_SIM)
  vtla_add_test(test_trainer SOURCES test_trainer.cpp LINK vtla::vtla)
  add_dependencies(test_trainer vtla_cli vtla_plugin_parallel_gripper vtla_plugin_dexterous_hand vtla_plugin_vit
    vtla_plugin_text vtla_plugin_prefix_transformer vtla_plugin_flow_matching)
endif()
# Data parallel without a policy: torchrun's environment, the local launcher on shell commands, and
# the Gloo process group between real ranks (this binary re-launched as 2 ranks on 127.0.0.1).
vtla_add_test(test_distributed SOURCES test_distributed.cpp LINK vtla::vtla)
# `vtla train` as a 2-rank job on recorded demonstrations: the 1-process losses within 1e-5 through
# --nproc and through torchrun's variables, exact resume, a killed rank, bad input.
if(VTLA_WITH_SIM)
  vtla_add_test(test_trainer_distributed SOURCES test_trainer_distributed.cpp LINK vtla::vtla)
  add_dependencies(test_trainer_distributed vtla_cli vtla_plugin_parallel_gripper vtla_plugin_resnet vtla_plugin_state
    vtla_plugin_concat vtla_plugin_regression)
endif()
