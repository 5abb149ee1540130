# encoder.vit against the PyTorch twins (tests/parity/twins/vit.py) and torchvision's
# VisionTransformer; fixtures from make_fixtures.py in tests/fixtures/parity/vit/.
vtla_add_test(test_vit_parity SOURCES test_vit_parity.cpp)
add_dependencies(test_vit_parity vtla_plugin_vit)
