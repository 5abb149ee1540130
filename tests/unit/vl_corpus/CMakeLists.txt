# The vision-language corpus: relations judged on the camera, projection against the picture,
# captions, determinism across --n and worker counts, the reader's round trip and its errors, and
# hostile files. The generator renders (MuJoCo + EGL), so the test is built with VTLA_WITH_SIM only.
if(NOT VTLA_WITH_SIM)
  return()
endif()
vtla_add_test(test_vl_corpus SOURCES test_vl_corpus.cpp LINK vtla::vtla)
add_dependencies(test_vl_corpus vtla_cli)
