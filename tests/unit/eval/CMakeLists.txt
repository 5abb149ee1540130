# Benchmark metrics (pure C++): smoothness, gripper change, max width, CI, the CSV and summary forms.
vtla_add_test(test_eval SOURCES test_metrics.cpp LINK vtla::vtla)
