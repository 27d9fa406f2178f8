#pragma once
// Turns the agents' per-step telemetry into the run's outputs: RunMetrics online, timeseries.csv
// rows, and summary.json at the end. Used by `tasksync sim` and by the coordinator alike.

#include <filesystem>
#include <span>

#include "tasksync/netem/delay_statistics.hpp"
#include "tasksync/runtime/run_metrics.hpp"
#include "tasksync/runtime/step_telemetry.hpp"
#include "tasksync/runtime/timeseries_writer.hpp"

namespace tasksync {

/// Keys a caller adds inside summary.json's metric objects: per agent (by id, as in summary.json)
/// and per directed link (scenario order; an empty object adds nothing).
struct SummaryAdditions {
  nlohmann::json agents = nlohmann::json::object();
  std::vector<nlohmann::json> links;
};

class RunRecorder {
 public:
  /// @throws std::runtime_error when out_dir or its files cannot be created.
  RunRecorder(const Scenario& scenario, const std::filesystem::path& out_dir);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Every agent's telemetry of one control step, in scenario order.
  void record(std::span<const StepTelemetry> agents);
  void set_link_result(int link, const LinkResult& result) { metrics_.set_link_result(link, result); }
  const RunMetrics& metrics() const { return metrics_; }
  /// Control steps recorded so far.
  long steps_recorded() const { return recorded_; }

  /// Closes timeseries.csv (and operator.csv) and writes summary.json: `run_keys` (mode, clock,
  /// status, run_id, ...), the provenance keys, then the metrics with `additions`, and
  /// wall_seconds. Returns the summary. @throws std::runtime_error naming the files that could
  /// not be written, after summary.json says so ("status": "failed", "error").
  nlohmann::json finish(nlohmann::json run_keys, double wall_seconds, const SummaryAdditions& additions = {});

 private:
  /// operator.csv's row and the counts, from the leader's telemetry of one step.
  void record_operator(const StepTelemetry& leader);
  /// summary.json's `operator` (docs/operator.md).
  nlohmann::json operator_summary() const;

  const Scenario& scenario_;
  std::filesystem::path out_dir_;
  CommunicationGraph graph_;
  RunMetrics metrics_;
  TimeseriesWriter csv_;
  std::FILE* links_csv_;  ///< links.csv: t, from, to, delay_configured, delay_effective
  std::FILE* operator_csv_ = nullptr;  ///< operator.csv: the leader's applied commands (with an operator)
  OperatorCounts operator_counts_;     ///< the leader's, as of its newest telemetry
  netem::DelayStatistics operator_latency_;  ///< wall_applied - wall_send [s], real-time clock
  std::vector<AgentSample> samples_;
  long recorded_ = 0;
};

/// Largest joint and parameter counts over the scenario's agents (timeseries.csv widths).
int max_dof(const Scenario& scenario);
int max_parameters(const Scenario& scenario);

}  // namespace tasksync
