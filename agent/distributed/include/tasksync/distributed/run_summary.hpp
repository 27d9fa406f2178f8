#pragma once
// The coordinator's part of summary.json (docs/reliability.md): the run-level keys it adds from
// the agents' final reports and from what it saw of the run, and the warnings.

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tasksync.pb.h"
#include "tasksync/distributed/clock_sync.hpp"
#include "tasksync/distributed/control_reject.hpp"
#include "tasksync/distributed/live_graph.hpp"
#include "tasksync/distributed/process_options.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/runtime/run_recorder.hpp"

namespace tasksync {

/// Per agent (scenario order): its final report, if it arrived.
using AgentReports = std::vector<std::optional<wire::AgentReportMsg>>;

/// Per link (scenario order): its statistics as its receiver reported them, with the count its
/// sender reported sent (0 without the sender's report); nullopt without the receiver's report.
std::vector<std::optional<wire::LinkReport>> reported_links(const Scenario& scenario, const AgentReports& reports);

/// What the coordinator knows of a run once it ended.
struct RunEnd {
  Clock clock = Clock::kVirtual;
  std::string run_id;
  std::string status;  ///< "ok", "failed" or "incomplete"
  std::string error;   ///< why it failed or is incomplete; empty when ok
  std::int64_t start_wall_ns = 0;  ///< START's wall time [ns]; 0 when no START was given or seen
  bool probed = false;             ///< the clock exchange took place
  std::optional<long> resumed_at;  ///< a restarted coordinator: the first step it recorded
  long telemetry_invalid = 0, telemetry_dropped = 0;
  RejectCounts<ControlReject> control_rejected;  ///< run-control messages the coordinator dropped
  /// Per link (scenario order): what DDS counted of its sender, as its receiver reported it
  /// (reported_links); nullopt without the receiver's report.
  std::vector<std::optional<transport::SenderCounters>> senders;
  std::vector<ClockEstimate> clocks;             ///< per agent (scenario order)
  /// Per agent (scenario order): the [from, to] control times recorded without it [s].
  std::vector<std::vector<std::pair<double, double>>> gaps;
};

struct RunSummary {
  nlohmann::json run_keys;      ///< for RunRecorder::finish
  SummaryAdditions additions;   ///< the clock keys inside agents and links, and links' dds_* keys
  std::vector<std::string> warnings;  ///< also under run_keys["warnings"], to print
};

/// @param links the links' results as recorded (RunMetrics::link_results, after reported_links)
RunSummary summarize_run(const Scenario& scenario, const RunEnd& end, const AgentReports& reports,
                         const LiveGraph& live_graph, const std::vector<LinkResult>& links);

}  // namespace tasksync
