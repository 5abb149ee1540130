# action_head.regression (see README.md): MLP baseline from the pooled conditioning.
vtla_add_plugin(regression SOURCES regression_head.cpp LINK vtla::nn)
