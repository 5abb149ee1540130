# Google Benchmark programs (configure with -DVTLA_BUILD_BENCH=ON). Each prints the threads and
# BLAS it ran with; bench/run puts them beside their Python twins in bench/reference/.
find_package(benchmark REQUIRED)

function(vtla_add_bench name)
  add_executable(${name} ${ARGN} bench_context.cpp)
  target_link_libraries(${name} PRIVATE vtla::core benchmark::benchmark ${CMAKE_DL_LIBS})
  set_target_properties(${name} PROPERTIES BUILD_RPATH "${CMAKE_BINARY_DIR}/lib")
endfunction()

vtla_add_bench(bench_safetensors bench_safetensors.cpp)
vtla_add_bench(bench_kinematics bench_kinematics.cpp)
target_compile_definitions(bench_kinematics PRIVATE VTLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
if(TARGET vtla::vtla)
  vtla_add_bench(bench_policy bench_policy.cpp)
  target_link_libraries(bench_policy PRIVATE vtla::vtla vtla::nn)
  target_compile_definitions(bench_policy PRIVATE VTLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(VTLA_WITH_SIM)
  vtla_add_bench(bench_tactile bench_tactile.cpp)
  target_link_libraries(bench_tactile PRIVATE vtla::vtla)
  target_compile_definitions(bench_tactile PRIVATE VTLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The tactile step against the physics step, geometric vs contact-point pressure, gripper and hand.
  vtla_add_bench(bench_sim bench_sim.cpp)
  target_link_libraries(bench_sim PRIVATE vtla::vtla)
  target_compile_definitions(bench_sim PRIVATE VTLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # A manipulation task's cost: env steps/s without and with 96 px cameras, the pool's 1 vs 2 workers.
  vtla_add_bench(bench_tasks bench_tasks.cpp)
  target_link_libraries(bench_tasks PRIVATE vtla::vtla)
  target_compile_definitions(bench_tasks PRIVATE VTLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
if(TARGET vtla::vtla)
  # vtla serve's cost beyond inference: the same observation through PolicyService::infer and as a
  # loopback WebSocket request, side by side (overhead = serve / act - 1).
  vtla_add_bench(bench_serve bench_serve.cpp)
  target_link_libraries(bench_serve PRIVATE vtla::vtla Boost::headers Threads::Threads)
  target_include_directories(bench_serve PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
  target_compile_definitions(bench_serve PRIVATE VTLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    VTLA_PLUGIN_DIR="${VTLA_PLUGIN_OUTPUT_DIR}")
endif()
