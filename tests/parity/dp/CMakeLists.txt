# Diffusion Policy plugins vs their PyTorch twins (twins/dp.py, make_fixtures.py beside this file).
# The diffusion head's UNet and schedule sources are compiled in too, to compare epsilon directly.
set(dp_head ${PROJECT_SOURCE_DIR}/plugins/heads/diffusion)
vtla_add_test(test_dp_parity SOURCES test_dp_parity.cpp ${dp_head}/unet1d.cpp ${dp_head}/noise_schedule.cpp
  LINK vtla::nn)
target_include_directories(test_dp_parity PRIVATE ${dp_head})
add_dependencies(test_dp_parity vtla_plugin_resnet vtla_plugin_diffusion)
