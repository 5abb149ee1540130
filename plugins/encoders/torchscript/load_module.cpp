// load_module: torch::jit::load on CPU with LibTorch's errors turned into a vtla::Error.
#include "load_module.hpp"

#include <filesystem>

#include "vtla/core/error.hpp"

namespace vtla::torchscript {

std::string torch_message(const std::exception& e) {
  const auto* c10 = dynamic_cast<const c10::Error*>(&e);
  const std::string s = c10 ? c10->what_without_backtrace() : e.what();
  const size_t err = s.rfind("Error: ");
  const size_t start = s.find("Traceback of TorchScript") != std::string::npos && err != std::string::npos
                           ? s.rfind('\n', err) + 1  // npos + 1 = 0: the line holding the last "Error: "
                           : 0;
  const size_t end = s.find('\n', start);
  return s.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

torch::jit::Module load_module(const std::string& path) {
  const std::string ctx = "encoder.torchscript: module " + path;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(ctx, "no such file (write it with torch.jit.save)");
  torch::jit::Module m;
  try {
    m = torch::jit::load(path, torch::Device(torch::kCPU));
  } catch (const std::exception& e) {  // c10::Error and the jit's own exceptions
    throw Error(ctx, "not a loadable TorchScript file (torch.jit.save of a traced or scripted module): " + torch_message(e));
  }
  if (!m.find_method("forward")) throw Error(ctx, "the TorchScript module has no forward() method");
  return m;
}

}  // namespace vtla::torchscript
