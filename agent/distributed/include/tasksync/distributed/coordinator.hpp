#pragma once
// `tasksync coordinator SCENARIO --out DIR`: waits for every agent, starts the run, aligns their
// telemetry by step index into the run's metrics and files, and stops the run.

#include <filesystem>

#include "tasksync/distributed/process_options.hpp"

namespace tasksync {

/// @return exit status: 0 done; 1 the run failed or was interrupted (summary.json still written,
///         "status" "failed" or "incomplete"). @throws ConfigError on bad input.
int run_coordinator(const ProcessOptions& options, const std::filesystem::path& out_dir);

}  // namespace tasksync
