// Fuzz target: a safetensors file as SafetensorsFile::open maps and validates it. Every entry it
// accepts must lie inside the mapping (each byte is read, so ASan sees any overrun), and writing the
// accepted tensors back with write_safetensors must give a file that opens to the same entries.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string_view>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path =
      vtla::fuzz::write_scratch("in.safetensors", std::string_view(reinterpret_cast<const char*>(data), size));
  try {
    const vtla::SafetensorsFile file = vtla::SafetensorsFile::open(path);
    std::vector<vtla::SafetensorsTensorView> views;
    volatile uint8_t sink = 0;
    for (const vtla::SafetensorsEntry& e : file.entries()) {
      if (e.nbytes() != static_cast<size_t>(e.numel()) * vtla::dtype_size(e.dtype))
        throw std::logic_error("accepted entry '" + e.name + "' whose byte span disagrees with dtype x shape");
      for (size_t i = 0; i < e.nbytes(); ++i) sink = sink ^ static_cast<uint8_t>(e.data[i]);
      views.push_back({e.name, e.dtype, e.shape, e.data, e.nbytes()});
    }
    const std::string copy = (vtla::fuzz::scratch_dir() / "copy.safetensors").string();
    vtla::write_safetensors(copy, views, file.metadata());
    const vtla::SafetensorsFile again = vtla::SafetensorsFile::open(copy);
    if (again.entries().size() != file.entries().size() || again.metadata() != file.metadata())
      throw std::logic_error("rewritten file differs in its entries or metadata");
    for (size_t i = 0; i < again.entries().size(); ++i) {
      const auto &a = file.entries()[i], &b = again.entries()[i];
      if (a.name != b.name || a.dtype != b.dtype || a.shape != b.shape || a.nbytes() != b.nbytes() ||
          (a.nbytes() && std::memcmp(a.data, b.data, a.nbytes()) != 0))
        throw std::logic_error("rewritten tensor '" + a.name + "' differs");
    }
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile file.
  }
  return 0;
}
