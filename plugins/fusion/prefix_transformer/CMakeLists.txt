# fusion.prefix_transformer (see README.md): the pi0 Gemma backbone producing the prefix KV cache.
vtla_add_plugin(prefix_transformer SOURCES prefix_transformer.cpp LINK vtla::nn)
