# `vtla probe`: the t interval, the linear probe on separable and on random features, the probe
# table (CSV round trip, merging encoders, markdown), an end-to-end probe of a scratch encoder on a
# small ObjTac written in the test (library and command line), and the bad-input errors.
vtla_add_test(test_encoder_probe SOURCES test_encoder_probe.cpp LINK vtla::vtla)
add_dependencies(test_encoder_probe vtla_cli vtla_plugin_vit)
