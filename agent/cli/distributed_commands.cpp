// `tasksync run`, `agent` and `coordinator`: the distributed pieces, which share their options.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <memory>
#include <utility>

#include "command.hpp"
#include "positive.hpp"
#include "summary_print.hpp"
#include "tasksync/distributed/agent_process.hpp"
#include "tasksync/distributed/coordinator.hpp"
#include "tasksync/distributed/launcher.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync::cli {
namespace {

struct DistributedOptions {
  ProcessOptions process;
  std::string clock = "virtual";
  int timeout_s = 0;
  bool ros2_mirror = false;
  std::string out;
};

std::shared_ptr<DistributedOptions> add_distributed_options(CLI::App* cmd) {
  const auto o = std::make_shared<DistributedOptions>();
  o->process.run_id.clear();
  cmd->add_option("scenario", o->process.scenario_file, "scenario YAML file")->required();
  cmd->add_option("--set", o->process.overrides, "override a scenario key: key.path=value (repeatable)");
  cmd->add_option("--clock", o->clock, "virtual (deterministic) or realtime (1 kHz wall clock)")
      ->check(CLI::IsMember({"virtual", "realtime"}));
  cmd->add_option("--run-id", o->process.run_id, "topic prefix shared by one run's processes");
  cmd->add_option("--domain", o->process.domain, "DDS domain id (default 0)");
  cmd->add_option("--dds-config", o->process.dds_config,
                  "Cyclone DDS XML config file, or a deploy/cyclonedds name: loopback, lan-multicast, "
                  "lan-unicast, ... (default: TASKSYNC_DDS_CONFIG, else CYCLONEDDS_URI, else loopback)");
  cmd->add_option("--timeout", o->timeout_s, "seconds to wait for peers before failing (default 60, or 3 per agent when more)")
      ->check(kPositive);
  cmd->add_flag("--ros2", o->ros2_mirror, "mirror every agent's outputs for ROS 2 (as --set ros2.mirror=true; docs/ros2.md)");
  return o;
}

/// The options as parsed, completed (--ros2, the clock, the timeout, whose default grows with the
/// agent count), and the scenario they name: loaded once, for the whole command.
std::pair<ProcessOptions, Scenario> resolve(const DistributedOptions& o) {
  ProcessOptions process = o.process;
  if (o.ros2_mirror) process.overrides.push_back("ros2.mirror=true");
  process.clock = o.clock == "realtime" ? Clock::kRealtime : Clock::kVirtual;
  Scenario scenario = load_scenario(process.scenario_file, process.overrides);
  process.timeout = o.timeout_s > 0 ? std::chrono::seconds(o.timeout_s) : default_timeout(scenario.agents.size());
  return {std::move(process), std::move(scenario)};
}

/// A run id unique on this host: the topic prefix that keeps concurrent runs apart.
std::string fresh_run_id() {
  return "r" + std::to_string(getpid()) + "x" + std::to_string(monotonic_ns() % 1000000007);
}

int launch(const Scenario& s, LaunchOptions options) {
  if (options.out_dir.empty()) options.out_dir = "runs/" + s.name;
  options.fresh_run_id = options.process.run_id.empty();
  if (options.fresh_run_id) options.process.run_id = fresh_run_id();
  const int status = run_launcher(s, options);
  const auto summary_file = options.out_dir / "summary.json";
  if (std::filesystem::exists(summary_file)) {
    std::ifstream in(summary_file);
    print_summary(nlohmann::json::parse(in), options.out_dir);
  }
  return status;
}

}  // namespace

void add_run_command(CLI::App& app, Commands& commands) {
  CLI::App* run = app.add_subcommand("run", "N agent processes + coordinator on this host over DDS");
  const auto o = add_distributed_options(run);
  struct RunOptions {
    std::string agent_wrapper, agent_priority = "idle";
  };
  const auto r = std::make_shared<RunOptions>();
  run->add_option("--out", o->out, "output directory (default runs/<scenario name>)");
  run->add_option("--status-port", o->process.status_port,
                  "serve the coordinator's /status and /metrics on 127.0.0.1 at this port (0: any free port)")
      ->check(CLI::Range(0, 65535));
  run->add_option("--agent-wrapper", r->agent_wrapper, "command prefix for each agent process, e.g. 'taskset -c 1'");
  run->add_option("--agent-priority", r->agent_priority,
                  "idle (default): under the virtual clock the agents take only CPU time nothing else wants "
                  "(SCHED_IDLE), so the coordinator and a live page stay responsive; normal: as any process. "
                  "Real-time agents run SCHED_FIFO either way")
      ->check(CLI::IsMember({"idle", "normal"}));
  commands.push_back({run,
                      [o, r] {
                        auto [process, scenario] = resolve(*o);
                        LaunchOptions options;
                        options.process = std::move(process);
                        options.out_dir = o->out;
                        options.agent_wrapper = r->agent_wrapper;
                        options.idle_agents = r->agent_priority == "idle";
                        return launch(scenario, options);
                      },
                      [] { return "launcher"; }});
}

void add_agent_command(CLI::App& app, Commands& commands) {
  CLI::App* agent = app.add_subcommand("agent", "one agent process (for LAN and containers)");
  const auto o = add_distributed_options(agent);
  const auto id = std::make_shared<int>(0);
  agent->add_option("--id", *id, "agent id in the scenario")->required();
  commands.push_back({agent,
                      [o, id] {
                        auto [process, scenario] = resolve(*o);
                        if (process.run_id.empty()) process.run_id = "default";
                        return run_agent(scenario, process, *id);
                      },
                      [id] { return "agent[" + std::to_string(*id) + "]"; }});
}

void add_coordinator_command(CLI::App& app, Commands& commands) {
  CLI::App* coordinator = app.add_subcommand("coordinator", "collects telemetry, writes the outputs");
  const auto o = add_distributed_options(coordinator);
  coordinator->add_option("--out", o->out, "output directory")->required();
  coordinator->add_option("--status-port", o->process.status_port,
                          "serve /status and /metrics on 127.0.0.1 at this port (0: any free port)")
      ->check(CLI::Range(0, 65535));
  // The launcher's own: it has made sure that no live run has the run id (docs/reliability.md).
  coordinator->add_flag("--run-id-checked", o->process.run_id_checked)->group("");
  commands.push_back({coordinator,
                      [o] {
                        auto [process, scenario] = resolve(*o);
                        if (process.run_id.empty()) process.run_id = "default";
                        return run_coordinator(scenario, process, o->out);
                      },
                      [] { return "coordinator"; }});
}

}  // namespace tasksync::cli
