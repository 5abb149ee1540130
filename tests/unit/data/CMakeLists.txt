# Episode (HDF5) and ObjTac formats: round trips, atomic writes, corrupt files, the training
# dataset (chunks, padding, batches, statistics), sync, meta.yaml validation and splits.
# test_episodes edits files with the HDF5 C API directly (a deleted dataset), so it links HDF5.
vtla_add_test(test_data
  SOURCES test_episodes.cpp test_episode_dataset.cpp test_objtac.cpp
  LINK vtla::vtla ${HDF5_C_LIBRARIES})
target_include_directories(test_data PRIVATE ${HDF5_C_INCLUDE_DIRS})
# ObjTac sensors: the trial record (sensor.yaml), old trials as the primary sensor, the tactile
# image of either sensor, require_objtac_sensors and the probe's sensor filter (no simulator).
vtla_add_test(test_objtac_sensors SOURCES test_objtac_sensors.cpp LINK vtla::vtla)
