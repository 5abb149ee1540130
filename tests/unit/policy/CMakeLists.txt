vtla_add_test(test_policy SOURCES test_policy.cpp LINK vtla::vtla)
# 100 AdamW steps for each of the paper's variants: the slowest test, give it room.
set_tests_properties(test_policy PROPERTIES TIMEOUT 1200)
