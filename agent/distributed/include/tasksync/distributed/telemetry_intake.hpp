#pragma once
// The coordinator's telemetry sink: checks what arrives on the telemetry channel and hands each
// step to the StepAligner and the LiveGraph, and each final report to the reports.

#include <chrono>
#include <string>
#include <vector>

#include "tasksync/distributed/live_graph.hpp"
#include "tasksync/distributed/run_summary.hpp"
#include "tasksync/distributed/step_aligner.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/transport/transport.hpp"

namespace tasksync {

/// An agent silent this long is taken to be down: the steps it owes are recorded without it,
/// and at the end it is named as lost.
inline constexpr auto kAgentLostAfter = std::chrono::seconds(2);

class TelemetryIntake final : public transport::Sink {
 public:
  /// @param record receives every complete step (StepAligner::Record)
  TelemetryIntake(const Scenario& scenario, bool realtime, StepAligner::Record record);

  /// A batch of steps or a final report, heard now; what does not parse or fit is counted.
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override;
  /// One decoded step of a known agent, heard at `now`.
  void file(const StepTelemetry& step, StepAligner::SteadyClock::time_point now);
  /// One agent's final report, heard at `now`; one of an unknown agent is counted as invalid.
  void report(const wire::AgentReportMsg& report, StepAligner::SteadyClock::time_point now);

  StepAligner& aligner() { return aligner_; }
  const StepAligner& aligner() const { return aligner_; }
  const LiveGraph& live_graph() const { return live_graph_; }
  const AgentReports& reports() const { return reports_; }
  /// Per link (scenario order): the newest T^ its receiver reported [s]; NaN before any.
  const std::vector<double>& effective_now() const { return effective_now_; }
  /// Telemetry that did not parse or fit the scenario.
  long invalid() const { return invalid_; }
  /// The first failure an agent reported (a failed step or report); empty while none.
  const std::string& failure() const { return failure_; }

 private:
  const Scenario& s_;
  CommunicationGraph graph_;
  StepAligner aligner_;
  LiveGraph live_graph_;
  AgentReports reports_;
  std::vector<double> effective_now_;
  long invalid_ = 0;
  std::string failure_;
  wire::Codec codec_;
  StepTelemetry step_;  ///< reused: decoding does not allocate once warm
};

}  // namespace tasksync
