#pragma once
// The `vtla` subcommands. Each file adds one subcommand to the app; main.cpp runs it and turns any
// error into one line on stderr and a non-zero exit.
#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace vtla {
class PluginRegistry;
class Policy;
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
void add_datagen_vl_corpus(CLI::App& datagen);  // VTLA_WITH_SIM only (cmd_datagen_vl_corpus.cpp)
void add_rollout_command(CLI::App& app);  // VTLA_WITH_SIM only
void add_task_command(CLI::App& app);     // VTLA_WITH_SIM only (cmd_task.cpp)
void add_objtac_command(CLI::App& app);
void add_train_command(CLI::App& app);     // cmd_train.cpp
void add_eval_command(CLI::App& app);      // cmd_eval.cpp
void add_serve_command(CLI::App& app);     // cmd_serve.cpp
void add_pretrain_command(CLI::App& app);  // cmd_pretrain.cpp: vision, tactile-mae
void add_align_command(CLI::App& app);     // cmd_pretrain.cpp
void add_probe_command(CLI::App& app);     // cmd_probe.cpp

// Shared helpers (common.cpp).
// A registry with every plugin found on the default search path.
PluginRegistry& default_registry();
// Parses "a,b,c" into numbers; `what` names the option in the error.
std::vector<double> parse_number_list(const std::string& text, const std::string& what);
// How a command names its policy (open_policy.cpp): a variant config or a checkpoint directory.
struct PolicyArgs {
  std::string command;   // for errors: "vtla serve"
  std::string config;    // variant YAML or checkpoint directory
  std::string weights;   // optional checkpoint whose weights and norm stats go on top
  std::string scale;
  std::vector<std::string> sets;
  uint64_t seed = 0;     // with random_init: the weights' seed
  int threads = 0;       // > 0: runtime.threads of a config
  bool random_init = false;
};
Policy open_policy(const PolicyArgs& args);

// Splits "a,b,c" at commas, dropping empty items ("a,,b" -> a, b).
std::vector<std::string> split_list(const std::string& text);

// This process's command line with `--nproc N` taken out, argv[0] as the executable's path: what
// each rank of a local data-parallel job runs (rank_command_line.cpp).
std::vector<std::string> rank_command_line();

}  // namespace vtla::cli
