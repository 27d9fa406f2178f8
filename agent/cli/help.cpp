// `tasksync help [CMD]`: what --help prints, of tasksync or of one command.

#include <CLI/CLI.hpp>
#include <iostream>
#include <memory>

#include "command.hpp"
#include "tasksync/scenario/config_node.hpp"

namespace tasksync::cli {

void add_help_command(CLI::App& app, Commands& commands) {
  const auto name = std::make_shared<std::string>();
  CLI::App* help = app.add_subcommand("help", "print this help, or that of the command CMD");
  help->add_option("CMD", *name, "the command whose help to print");
  commands.push_back({help, [&app, name] {
                        if (name->empty()) {
                          // Not app.help(): with `help` selected it would print help's own.
                          std::cout << app.get_formatter()->make_help(&app, app.get_name(), CLI::AppFormatMode::Normal);
                          return 0;
                        }
                        std::string known;
                        for (const CLI::App* command : app.get_subcommands([](const CLI::App*) { return true; })) {
                          if (command->get_name() == *name) {
                            std::cout << command->help(app.get_name());
                            return 0;
                          }
                          known += (known.empty() ? "" : ", ") + command->get_name();
                        }
                        throw ConfigError("help " + *name + ": no such command; the commands: " + known);
                      }});
}

}  // namespace tasksync::cli
