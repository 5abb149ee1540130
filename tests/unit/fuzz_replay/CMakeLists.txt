# The fuzz targets (tests/fuzz/fuzz_*.cpp) replayed in every test run, without clang: each harness
# is compiled once more here (its LLVMFuzzerTestOneInput renamed vtla_fuzz_<target>) against the
# built libraries, and one test runs every file of tests/fuzz/corpus/<target>/ and
# tests/fuzz/regressions/<target>/ through it. The task target needs the simulator build.
set(VTLA_FUZZ_DIR ${PROJECT_SOURCE_DIR}/tests/fuzz)
set(VTLA_FUZZ_REPLAY_TARGETS safetensors config urdf layout forces_csv episode objtac wire)
if(VTLA_WITH_SIM)
  list(APPEND VTLA_FUZZ_REPLAY_TARGETS task)
endif()
set(VTLA_FUZZ_REPLAY_SOURCES test_fuzz_replay.cpp)
foreach(target ${VTLA_FUZZ_REPLAY_TARGETS})
  set(harness ${VTLA_FUZZ_DIR}/fuzz_${target}.cpp)
  list(APPEND VTLA_FUZZ_REPLAY_SOURCES ${harness})
  set_source_files_properties(${harness} PROPERTIES COMPILE_DEFINITIONS LLVMFuzzerTestOneInput=vtla_fuzz_${target})
endforeach()
vtla_add_test(test_fuzz_replay SOURCES ${VTLA_FUZZ_REPLAY_SOURCES} LINK vtla::vtla console_bridge::console_bridge)
target_include_directories(test_fuzz_replay PRIVATE ${VTLA_FUZZ_DIR} ${PROJECT_SOURCE_DIR})
target_compile_definitions(test_fuzz_replay PRIVATE VTLA_FUZZ_DIR="${VTLA_FUZZ_DIR}"
  $<$<BOOL:${VTLA_WITH_SIM}>:VTLA_FUZZ_REPLAY_TASK=1>)
