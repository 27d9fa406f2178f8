#pragma once
// `tasksync agent SCENARIO --id I`: one agent (plant + controller + receive path) as a process,
// exchanging r_i over the transport and reporting to the coordinator.

#include "tasksync/distributed/process_options.hpp"

namespace tasksync {

/// Runs agent `id` to the end of the scenario or until STOP / SIGINT / SIGTERM.
/// @return exit status: 0 done, 1 failed (diverged, timed out, transport error).
/// @throws ConfigError on bad input (exit status 2).
int run_agent(const ProcessOptions& options, int id);

}  // namespace tasksync
