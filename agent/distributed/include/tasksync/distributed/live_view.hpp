#pragma once
// The coordinator's live view of a run, served by StatusServer: GET /status (JSON) and
// GET /metrics (Prometheus text format).

#include <string>
#include <utility>

#include "tasksync/distributed/telemetry_intake.hpp"
#include "tasksync/runtime/run_metrics.hpp"

namespace tasksync {

/// The body and content type for `target` ("/status", "/metrics"); an empty body for any other.
std::pair<std::string, std::string> live_view(const std::string& target, const Scenario& scenario,
                                              const RunMetrics& metrics, const TelemetryIntake& telemetry);

}  // namespace tasksync
