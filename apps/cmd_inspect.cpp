// vtla inspect CONFIG: compose a variant and print its module tree with parameter counts and the
// analytic FLOPs of one act() (vtla/policy/flops.hpp). Parameters are built on the `meta` device,
// so even the paper scale is counted without memory; the FLOPs come from the config alone.
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/core/config.hpp"
#include "vtla/policy/flops.hpp"
#include "vtla/policy/policy.hpp"

namespace vtla::cli {

void add_inspect_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("inspect", "Compose a variant; print its modules, parameters and FLOPs per act()");
  auto file = std::make_shared<std::string>();
  auto sets = std::make_shared<std::vector<std::string>>();
  auto json = std::make_shared<bool>(false);
  auto scale = std::make_shared<std::string>();
  auto steps = std::make_shared<int>(0);
  cmd->add_option("config", *file, "Variant config, e.g. configs/variants/omnivtla.yaml")->required();
  cmd->add_option("--set", *sets, "Override a.b.c=value, repeatable");
  cmd->add_flag("--json", *json, "Print JSON {total_params, trainable_params, modules[], flops{}}");
  cmd->add_option("--scale", *scale, "tiny | paper (swaps the variant's scale file)");
  cmd->add_option("--steps", *steps, "Head steps counted in the FLOPs (0 = the head's default)")
      ->check(CLI::NonNegativeNumber);
  cmd->callback([file, sets, json, scale, steps] {
    ConfigNode cfg = load_variant(*file, *scale, *sets);
    ComposeOptions options;
    options.meta = true;
    Composition c = Composition::compose(cfg, default_registry(), options);
    const FlopReport flops = analytic_flops(c, *steps);
    if (*json) {
      nlohmann::json j = nlohmann::json::parse(inspection_json(c));
      j["flops"] = nlohmann::json::parse(flops_json(flops));
      std::cout << j.dump(2) << "\n";
    } else {
      std::cout << format_inspection(c) << format_flops(flops);
    }
  });
}

}  // namespace vtla::cli
