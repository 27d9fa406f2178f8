// `tasksync ps` and `tasksync echo`: introspection of a running group (docs/transport.md), from
// DDS's discovery data and output topics.

#include <CLI/CLI.hpp>
#include <memory>

#include "command.hpp"
#include "positive.hpp"
#include "tasksync/distributed/introspection.hpp"

namespace tasksync::cli {
namespace {

struct Looking {
  IntrospectionOptions options;
  double wait_s;
};

std::shared_ptr<Looking> add_introspection_options(CLI::App* cmd, double wait_s, const char* wait_help) {
  const auto o = std::make_shared<Looking>(Looking{{}, wait_s});
  cmd->add_option("--run-id", o->options.run_id, "only this run (default: every run on the domain)");
  cmd->add_option("--domain", o->options.process.domain, "DDS domain id (default 0)");
  cmd->add_option("--dds-config", o->options.process.dds_config,
                  "Cyclone DDS XML config file or shipped name, as for run (default: loopback)");
  cmd->add_flag("--json", o->options.json, "JSON instead of text");
  cmd->add_option("--wait", o->wait_s, wait_help)->check(kPositive);
  return o;
}

/// The options with --wait in place.
IntrospectionOptions resolve(const Looking& o) {
  IntrospectionOptions options = o.options;
  options.wait = std::chrono::milliseconds(static_cast<long>(o.wait_s * 1000));
  return options;
}

}  // namespace

void add_ps_command(CLI::App& app, Commands& commands) {
  CLI::App* ps = app.add_subcommand("ps", "list the live agents and coordinators on the DDS domain");
  const auto o = add_introspection_options(ps, 2.0, "seconds to listen for participants and their steps (default 2)");
  commands.push_back({ps, [o] { return run_ps(resolve(*o)); }});
}

void add_echo_command(CLI::App& app, Commands& commands) {
  struct Echo {
    int agent = 0;
    long count = 0;
  };
  const auto e = std::make_shared<Echo>();
  CLI::App* echo = app.add_subcommand("echo", "print one agent's r_i samples live, decoded");
  echo->add_option("agent", e->agent, "agent id")->required();
  const auto o = add_introspection_options(echo, 10.0, "seconds to wait for the agent to be running (default 10)");
  echo->add_option("--count", e->count, "stop after this many samples (default: until the agent is done)")
      ->check(kPositive);
  commands.push_back({echo, [o, e] { return run_echo(resolve(*o), e->agent, e->count); }});
}

}  // namespace tasksync::cli
