#pragma once
// What a subcommand gives main: its options are declared on a CLI::App, its work runs after the
// parse. One file per command (or per group sharing options) registers it: add_<name>_command.

#include <functional>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace tasksync::cli {

// Exit status: 0 done; 1 the run failed; 2 bad input (config, arguments).
inline constexpr int kExitFailed = 1;
inline constexpr int kExitBadInput = 2;

struct Command {
  CLI::App* app;           ///< the subcommand, parsed when selected
  std::function<int()> run;  ///< the work: its exit status; exceptions map to 1 or 2 in main
  /// Names every line this process logs (docs/architecture.md#logs); empty: "tasksync".
  std::function<std::string()> process_name = {};
};
using Commands = std::vector<Command>;

void add_sim_command(CLI::App& app, Commands& commands);
void add_check_command(CLI::App& app, Commands& commands);
void add_report_command(CLI::App& app, Commands& commands);
void add_sweep_command(CLI::App& app, Commands& commands);
void add_sweep_report_command(CLI::App& app, Commands& commands);
void add_run_command(CLI::App& app, Commands& commands);
void add_agent_command(CLI::App& app, Commands& commands);
void add_coordinator_command(CLI::App& app, Commands& commands);
void add_ps_command(CLI::App& app, Commands& commands);
void add_echo_command(CLI::App& app, Commands& commands);
/// `help [CMD]`: after the others, to know them all.
void add_help_command(CLI::App& app, Commands& commands);

}  // namespace tasksync::cli
