#pragma once
// `tasksync sim`: every agent in one process, neighbours' outputs delivered through each link's
// delay model by linear interpolation of the sender's history (the reference for distributed runs).

#include <filesystem>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "tasksync/scenario/scenario.hpp"
#include "tasksync/control/task_space_controller.hpp"

namespace tasksync {

struct SimulationProgress {
  double t;                  ///< scenario time reached [s]
  double duration;           ///< [s]
  double worst_sync_error;   ///< largest neighbour-pair |X_b - X_a| now [m]
};

struct SimulationResult {
  bool ok = true;
  std::string error;        ///< why the run stopped early, when !ok
  nlohmann::json summary;   ///< as written to summary.json
};

/// What a failed StepStatus means, for messages.
const char* describe(StepStatus status);

/// Runs the scenario and writes summary.json and timeseries.csv into out_dir (created if
/// missing). A run that fails midway (singular arm, divergence) still writes what it has, with
/// "status": "failed" and the reason. `run_id` names the run in summary.json (empty: the id
/// derived from the resolved scenario, derive_run_id). @throws std::runtime_error if out_dir
/// cannot be written.
SimulationResult run_simulation(const Scenario& scenario, const std::filesystem::path& out_dir,
                                const std::function<void(const SimulationProgress&)>& progress = {},
                                const std::string& run_id = {});

}  // namespace tasksync
