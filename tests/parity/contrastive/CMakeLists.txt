# The contrastive objectives (vtla/train/contrastive.hpp) against their PyTorch twins
# (tests/parity/twins/contrastive.py): losses and gradients within 1e-5, fixtures from
# make_fixtures.py in tests/fixtures/parity/contrastive/.
vtla_add_test(test_contrastive_parity SOURCES test_contrastive_parity.cpp LINK vtla::vtla)
