#pragma once
// The Slurm executor of `tasksync sweep` (docs/campaigns.md#on-a-slurm-cluster): the points still
// to run become one job array, DIR/slurm/sweep.sbatch; each array task runs its share of them one
// after another through `tasksync sweep --point`, writing into the campaign directory, which the
// nodes share. `tasksync sweep --collect DIR` (or --wait) then imports them.

#include <filesystem>
#include <string>
#include <vector>

#include "tasksync/campaign/campaign.hpp"

namespace tasksync::campaign {

/// Slurm's default MaxArraySize is 1001: indices 0..1000.
inline constexpr int kMaxArrayTasks = 1000;

struct SlurmOptions {
  int tasks = 0;            ///< array tasks; 0: one per point, at most kMaxArrayTasks
  std::string sbatch_args;  ///< more sbatch options (partition, time, ...), split at whitespace
  bool wait = false;        ///< return once the array has ended (sbatch --wait)
};

/// The job script: an array of `tasks` tasks over `run_ids`, task t running the points t,
/// t + tasks, t + 2 tasks, ... (strided, so that a grid whose cost grows along an axis spreads
/// evenly); its output and error files in `dir`/slurm/. `dir` and `self_exe` must be absolute:
/// the script runs on another node, in another working directory.
std::string sbatch_script(const std::filesystem::path& dir, const std::vector<std::string>& run_ids, int tasks,
                          const std::string& self_exe);

/// sbatch as found on PATH. @throws ConfigError when it is not there.
std::string find_sbatch();

/// Writes DIR/slurm/sweep.sbatch for `todo` and submits it with sbatch; prints the job id. With
/// `wait`, returns once every array task has ended. @return the job id.
/// @throws ConfigError when sbatch is not on PATH; std::runtime_error with sbatch's own error
/// when it refuses the job.
std::string submit_slurm(const std::filesystem::path& dir, const std::vector<const Point*>& todo,
                         const SlurmOptions& options, const std::string& self_exe);

}  // namespace tasksync::campaign
