// vtla plugins: every plugin type found on the search path, with its kind, version and library.
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::cli {

void add_plugins_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("plugins", "List plugin types: kind, type, version, library path");
  auto verbose = std::make_shared<bool>(false);
  cmd->add_flag("-v,--verbose", *verbose, "Also print each type's parameters and the search path");
  cmd->callback([verbose] {
    PluginRegistry& reg = default_registry();
    auto types = reg.types();
    size_t wk = 4, wt = 4;
    for (const auto& t : types) {
      wk = std::max(wk, t.kind.size());
      wt = std::max(wt, t.type.size());
    }
    std::cout << std::left << std::setw(wk) << "kind" << "  " << std::setw(wt) << "type" << "  " << std::setw(8)
              << "version" << "  library\n";
    for (const auto& t : types) {
      std::cout << std::left << std::setw(wk) << t.kind << "  " << std::setw(wt) << t.type << "  " << std::setw(8)
                << t.version << "  " << t.library_path << "\n";
      if (*verbose)
        for (size_t i = 0; i < t.schema.n_params; ++i) {
          const auto& p = t.schema.params[i];
          std::cout << "    " << p.name << " (" << p.type << ")"
                    << ((p.flags & VTLA_PARAM_REQUIRED) ? " required" : "")
                    << (p.default_yaml ? std::string(" default ") + p.default_yaml : std::string())
                    << (p.doc && *p.doc ? std::string(": ") + p.doc : std::string()) << "\n";
        }
    }
    if (types.empty()) std::cout << "(no plugins found)\n";
    if (*verbose) {
      std::cout << "search path:\n";
      for (const auto& d : PluginRegistry::default_search_dirs()) std::cout << "  " << d << "\n";
    }
    for (const auto& d : reg.diagnostics()) std::cerr << "vtla: warning: " << d << "\n";
  });
}

}  // namespace vtla::cli
