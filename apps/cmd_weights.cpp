// vtla weights inspect FILE.safetensors: name, dtype and shape of each tensor, plus metadata.
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/safetensors.hpp"

namespace vtla::cli {

void add_weights_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("weights", "Work with safetensors weight files");
  cmd->require_subcommand(1);
  auto* inspect = cmd->add_subcommand("inspect", "List tensors (name, dtype, shape) and metadata");
  auto file = std::make_shared<std::string>();
  inspect->add_option("file", *file, "A .safetensors file")->required();
  inspect->callback([file] {
    SafetensorsFile st = SafetensorsFile::open(*file);
    size_t wn = 4;
    for (const auto& e : st.entries()) wn = std::max(wn, e.name.size());
    std::cout << std::left << std::setw(wn) << "name" << "  " << std::setw(5) << "dtype" << "  shape\n";
    int64_t total = 0;
    for (const auto& e : st.entries()) {
      std::cout << std::left << std::setw(wn) << e.name << "  " << std::setw(5) << dtype_name(e.dtype) << "  "
                << shape_string(e.shape) << "\n";
      total += e.numel();
    }
    std::cout << st.entries().size() << " tensors, " << total << " elements, " << st.file_size() << " bytes\n";
    if (!st.metadata().empty()) {
      std::cout << "metadata:\n";
      for (const auto& [k, v] : st.metadata()) std::cout << "  " << k << ": " << v << "\n";
    }
  });
}

}  // namespace vtla::cli
