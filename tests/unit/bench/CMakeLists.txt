# Benchmark metrics (pure C++): smoothness, gripper change, max width, CI, the CSV and summary forms.
vtla_add_test(test_bench_metrics SOURCES test_bench_metrics.cpp LINK vtla::vtla)
