#pragma once
// `tasksync run SCENARIO --out DIR`: the coordinator and N agent processes on this host, over
// DDS, supervised: signals forwarded, no child left behind, the failing part named.

#include <filesystem>

#include "tasksync/distributed/process_options.hpp"

namespace tasksync {

struct LaunchOptions {
  ProcessOptions process;
  std::filesystem::path out_dir;
  /// Command prefix for every agent (e.g. "taskset -c 1", "valgrind"), split on spaces.
  std::string agent_wrapper;
};

/// @return exit status: 0 when the coordinator and every agent succeeded, else 1.
int run_launcher(const LaunchOptions& options);

}  // namespace tasksync
