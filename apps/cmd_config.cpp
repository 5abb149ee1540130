// vtla config resolve FILE [--set a.b=v]...: the merged YAML after `base:` chains and overrides.
#include <iostream>

#include "commands.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/core/config.hpp"

namespace vtla::cli {

void add_config_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("config", "Work with YAML configs");
  cmd->require_subcommand(1);
  auto* resolve = cmd->add_subcommand("resolve", "Print the merged config (base: chains and --set applied)");
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  resolve->add_option("file", *file, "Config file")->required();
  auto scale = std::make_shared<std::string>();
  auto expand = std::make_shared<bool>(false);
  resolve->add_option("--set", *sets, "Override a.b.c=value (YAML value), repeatable");
  resolve->add_option("--scale", *scale, "tiny | paper: swap the scale file the config sits on");
  resolve->add_flag("--expand-presets", *expand, "Expand `preset:` blocks (what composition sees)");
  resolve->callback([file, sets, scale, expand] {
    ConfigNode c = load_config(*file, *sets, *scale);
    std::cout << to_yaml(*expand ? expand_presets(c) : c);
  });
}

}  // namespace vtla::cli
