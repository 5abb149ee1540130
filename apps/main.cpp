// vtla: the OmniVTLA SDK command line. Subcommands live one per file in this folder.
#include <iostream>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/version.hpp"

namespace {
// Errors print as one line: the first line of the message.
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"vtla - the OmniVTLA vision-tactile-language-action SDK (" VTLA_SDK_VERSION ")"};
  app.set_version_flag("--version", std::string("vtla ") + VTLA_SDK_VERSION + " (LibTorch " + VTLA_TORCH_VERSION + ")");
  app.require_subcommand(1);
  vtla::cli::add_plugins_command(app);
  vtla::cli::add_config_command(app);
  vtla::cli::add_inspect_command(app);
  vtla::cli::add_weights_command(app);
  vtla::cli::add_robot_command(app);
  vtla::cli::add_tactile_command(app);
  vtla::cli::add_act_command(app);
  vtla::cli::add_encode_command(app);
  vtla::cli::add_objtac_command(app);
  vtla::cli::add_train_command(app);
  vtla::cli::add_eval_command(app);
  vtla::cli::add_serve_command(app);
  vtla::cli::add_pretrain_command(app);
  vtla::cli::add_align_command(app);
  vtla::cli::add_probe_command(app);
#ifdef VTLA_WITH_SIM
  vtla::cli::add_datagen_command(app);
  vtla::cli::add_rollout_command(app);
  vtla::cli::add_task_command(app);
#endif
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const vtla::Error& e) {
    std::cerr << "vtla: error: " << first_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "vtla: error: " << first_line(e.what()) << "\n";
    return 1;
  }
  return 0;
}
