#pragma once
// Loading a TorchScript file: LibTorch's c10::Error (missing, truncated, not a TorchScript zip,
// no forward) becomes one vtla::Error line naming the file; forward() failures are shortened the
// same way by the encoder (torch_message).
#include <string>

#include <torch/script.h>

namespace vtla::torchscript {

torch::jit::Module load_module(const std::string& path);

// The one line of a LibTorch error worth showing: the interpreter's final "RuntimeError: ..." line
// when there is a TorchScript traceback, else the first line (no backtrace).
std::string torch_message(const std::exception& e);

}  // namespace vtla::torchscript
