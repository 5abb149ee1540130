# encoder.torchscript (see README.md): a user's TorchScript module (torch.jit.save) as an encoder,
# its parameters registered in the vtla Module so they train, save and load with the policy.
vtla_add_plugin(torchscript
  SOURCES torchscript_encoder.cpp load_module.cpp jit_state.cpp module_input.cpp module_output.cpp
  LINK vtla::nn)
