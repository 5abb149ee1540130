vtla_add_test(test_nn SOURCES test_nn.cpp LINK vtla::nn)
