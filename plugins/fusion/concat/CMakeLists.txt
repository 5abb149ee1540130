# fusion.concat (see README.md): Diffusion Policy's concatenated global conditioning.
vtla_add_plugin(concat SOURCES concat_fusion.cpp)
