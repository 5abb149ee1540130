// vtla inspect CONFIG: compose a variant and print its module tree with parameter counts.
// Parameters are built on the `meta` device, so even the paper scale is counted without memory.
#include <iostream>

#include "commands.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/core/config.hpp"
#include "vtla/policy/policy.hpp"

namespace vtla::cli {

void add_inspect_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect", "Compose a variant and print its modules and parameter counts");
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  auto scale = std::make_shared<std::string>();
  cmd->add_option("config", *file, "Variant config, e.g. configs/variants/omnivtla.yaml")->required();
  cmd->add_option("--set", *sets, "Override a.b.c=value, repeatable");
  cmd->add_flag("--json", *json, "Print JSON {total_params, trainable_params, modules[]}");
  cmd->add_option("--scale", *scale, "tiny | paper (swaps the variant's scale file)");
  cmd->callback([file, sets, json, scale] {
    ConfigNode cfg = load_variant(*file, *scale, *sets);
    ComposeOptions options;
    options.meta = true;
    Composition c = Composition::compose(cfg, default_registry(), options);
    std::cout << (*json ? inspection_json(c) + "\n" : format_inspection(c));
  });
}

}  // namespace vtla::cli
