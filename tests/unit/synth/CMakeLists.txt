# Synthetic ObjTac (built with VTLA_WITH_SIM): the object table, label-following physics, the touch
# process, and `vtla datagen objtac --scale 0.02` end to end (read back, synchronised, linear probe).
vtla_add_test(test_synth SOURCES test_synth_objtac.cpp LINK vtla::vtla)
add_dependencies(test_synth vtla_cli)
# Two sensors: `vtla datagen objtac --sensors paxini_gripper,paxini_hand` on three objects (each
# sensor's trials, taxel counts, the primary's trials unchanged, images, probe, require_objtac_sensors).
vtla_add_test(test_synth_objtac_sensors SOURCES test_synth_objtac_sensors.cpp LINK vtla::vtla)
add_dependencies(test_synth_objtac_sensors vtla_cli)
