// tasksync: one binary, subcommands as DESIGN.md's contract lists them; each declares its options
// and its work in its own file (command.hpp). main parses, names the process and maps exceptions
// to the exit status: 0 done; 1 the run failed; 2 bad input (config, arguments).

#include <CLI/CLI.hpp>
#include <algorithm>

#include "command.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/version/build_info.hpp"

int main(int argc, char** argv) {
  using namespace tasksync::cli;
  CLI::App app{"tasksync: task-space synchronization of heterogeneous manipulators (Liu & Chopra)"};
  app.set_version_flag("--version", tasksync::version_text(), "print the version, git revision and libraries");
  app.require_subcommand(1);
  app.fallthrough();  // --log-level after the subcommand too
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "lowest level written on stderr: error, warn, info, debug (default info)")
      ->check(CLI::IsMember({"error", "warn", "info", "debug"}));
  Commands commands;
  for (auto add : {add_sim_command, add_check_command, add_report_command, add_sweep_command, add_sweep_report_command,
                   add_run_command, add_agent_command, add_coordinator_command, add_ps_command, add_echo_command, add_help_command}) {
    add(app, commands);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  const Command& command = *std::find_if(commands.begin(), commands.end(), [](const Command& c) { return c.app->parsed(); });
  tasksync::log::configure(command.process_name ? command.process_name() : "tasksync",
                           tasksync::log::parse_level(log_level));
  try {
    return command.run();
  } catch (const tasksync::ConfigError& e) {
    tasksync::log::error(e.what());
    return kExitBadInput;
  } catch (const tasksync::transport::SecurityError& e) {  // the material refuses: bad input too
    tasksync::log::error(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    tasksync::log::error(e.what());
    return kExitFailed;
  }
}
