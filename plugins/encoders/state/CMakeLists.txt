# encoder.state (see README.md): Linear projection of the proprioception state to one token.
vtla_add_plugin(state SOURCES state_encoder.cpp LINK vtla::nn)
