#pragma once
// `tasksync run SCENARIO --out DIR`: the coordinator and N agent processes on this host, over
// DDS, supervised: signals forwarded, no child left behind, the failing part named.

#include <filesystem>

#include "tasksync/distributed/process_options.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

struct LaunchOptions {
  ProcessOptions process;
  std::filesystem::path out_dir;
  /// Command prefix for every agent (e.g. "taskset -c 1", "valgrind"), split on spaces.
  std::string agent_wrapper;
  /// Under the virtual clock the agents run SCHED_IDLE: their numbers do not depend on when they
  /// run, so they take only the CPU time nothing else on this host wants, and the coordinator, its
  /// live view and the browser showing it stay responsive (docs/live-view.md). False: the agents
  /// are scheduled as any process. Real-time agents run SCHED_FIFO either way.
  bool idle_agents = true;
  /// The run id was made for this run (unique on the host): no other run can be live with it.
  bool fresh_run_id = false;
};

/// `scenario`: options.process's file with its overrides, loaded (the processes started load it again).
/// A run id given by the user that a live run already has is refused before any process starts.
/// @return exit status: 0 when the coordinator and every agent succeeded; 2 when the coordinator
/// refused its input (a taken status port); else 1.
/// @throws ConfigError (exit 2) for the security material, the participant indices, the run id.
int run_launcher(const Scenario& scenario, const LaunchOptions& options);

}  // namespace tasksync
