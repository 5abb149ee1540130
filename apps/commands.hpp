#pragma once
// The `vtla` subcommands. Each file adds one subcommand to the app; main.cpp runs it and turns any
// error into one line on stderr and a non-zero exit.
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vtla {
class PluginRegistry;
}  // namespace vtla

namespace vtla::cli {

void add_plugins_command(CLI::App& app);
void add_config_command(CLI::App& app);
void add_inspect_command(CLI::App& app);
void add_weights_command(CLI::App& app);
void add_robot_command(CLI::App& app);
void add_tactile_command(CLI::App& app);
void add_tactile_stability(CLI::App& tactile);  // cmd_tactile_stability.cpp
void add_act_command(CLI::App& app);
void add_encode_command(CLI::App& app);
void add_datagen_command(CLI::App& app);  // VTLA_WITH_SIM only
void add_datagen_demos(CLI::App& datagen);  // VTLA_WITH_SIM only (cmd_datagen_demos.cpp)
void add_rollout_command(CLI::App& app);  // VTLA_WITH_SIM only
void add_task_command(CLI::App& app);     // VTLA_WITH_SIM only (cmd_task.cpp)
void add_objtac_command(CLI::App& app);
void add_train_command(CLI::App& app);     // cmd_train.cpp
void add_eval_command(CLI::App& app);      // cmd_eval.cpp

// Shared helpers (common.cpp).
// A registry with every plugin found on the default search path.
PluginRegistry& default_registry();
// Parses "a,b,c" into numbers; `what` names the option in the error.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);
// Splits "a,b,c" at commas, dropping empty items ("a,,b" -> a, b).
std::vector<std::string> split_list(const std::string& text);

}  // namespace vtla::cli
