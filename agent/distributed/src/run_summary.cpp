#include "tasksync/distributed/run_summary.hpp"

namespace tasksync {
namespace {

/// The scenario index of link from -> to (agent ids), or -1.
int link_index(const Scenario& s, std::uint32_t from, std::uint32_t to) {
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    if (s.agents[s.links[k].from].id == static_cast<int>(from) && s.agents[s.links[k].to].id == static_cast<int>(to)) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

/// `loop`, `rejected` and `telemetry_unsent` from the reports, into `keys`.
void add_report_keys(const AgentReports& reports, const RejectCounts<ControlReject>& coordinator_rejected,
                     nlohmann::json& keys, std::vector<std::string>& warnings) {
  nlohmann::json loops = nlohmann::json::object();
  // Input validation's drops that belong to no link (docs/reliability.md).
  nlohmann::json rejected_outputs = nlohmann::json::object();
  nlohmann::json rejected_control = {{"coordinator", coordinator_rejected.to_json()}};
  nlohmann::json telemetry_unsent = nlohmann::json::object();
  for (const auto& report : reports) {
    if (!report) continue;
    const std::string id = std::to_string(report->agent());
    if (report->telemetry_unsent() > 0) {
      warnings.push_back("agent " + id + " dropped " + std::to_string(report->telemetry_unsent()) +
                         " telemetry batches no coordinator took in time");
    }
    telemetry_unsent[id] = report->telemetry_unsent();
    if (report->has_loop()) {
      const wire::LoopStatsMsg& l = report->loop();
      loops[id] = {{"steps", l.steps()},
                   {"deadline_misses", l.deadline_misses()},
                   {"lateness_p50", l.lateness_p50()},
                   {"lateness_p99", l.lateness_p99()},
                   {"lateness_max", l.lateness_max()},
                   {"sched_fifo", l.realtime_scheduling()}};
    }
    RejectCounts<SampleReject> outputs;
    outputs.add_named(report->outputs_rejected_unattributed());
    rejected_outputs[id] = outputs.to_json();
    RejectCounts<ControlReject> control;
    control.add_named(report->control_rejected());
    rejected_control[id] = control.to_json();
  }
  if (!loops.empty()) keys["loop"] = loops;
  keys["rejected"] = {{"outputs_unattributed", rejected_outputs}, {"control", rejected_control}};
  keys["telemetry_unsent"] = telemetry_unsent;
}

/// Each reported link's `dds_*` keys: the transport's counts, so the runtime's RunMetrics, which
/// knows no DDS, leaves them to this layer.
void add_sender_keys(const RunEnd& end, SummaryAdditions& additions) {
  for (std::size_t k = 0; k < end.senders.size(); ++k) {
    if (!end.senders[k]) continue;
    const transport::SenderCounters& c = *end.senders[k];
    additions.links[k].update({{"dds_deadline_missed", c.deadline_missed},
                               {"dds_liveliness_lost", c.liveliness_lost},
                               {"dds_arrivals_overflowed", c.arrivals_overflowed}});
  }
}

/// summary.json's `telemetry_gaps`: per agent id with a gap, its [from, to] intervals.
nlohmann::json gap_keys(const Scenario& s, const RunEnd& end, std::vector<std::string>& warnings) {
  nlohmann::json gaps = nlohmann::json::object();
  for (std::size_t a = 0; a < s.agents.size(); ++a) {
    const auto& agent_gaps = end.gaps[a];
    if (agent_gaps.empty()) continue;
    nlohmann::json intervals = nlohmann::json::array();
    for (const auto& [from, to] : agent_gaps) intervals.push_back({from, to});
    gaps[std::to_string(s.agents[a].id)] = intervals;
    warnings.push_back("agent " + std::to_string(s.agents[a].id) + ": " + std::to_string(intervals.size()) +
                       " telemetry gap(s), first from t = " + std::to_string(agent_gaps.front().first) +
                       " s: the metrics leave those steps out");
  }
  return gaps;
}

}  // namespace

std::vector<std::optional<wire::LinkReport>> reported_links(const Scenario& scenario, const AgentReports& reports) {
  std::vector<std::optional<wire::LinkReport>> out(scenario.links.size());
  for (const auto& report : reports) {
    if (!report) continue;
    for (const wire::LinkStatsMsg& l : report->links()) {
      const int link = link_index(scenario, l.from(), l.to());
      if (link < 0) continue;
      wire::LinkReport reported = wire::get_link(l);
      const auto& sender = reports[scenario.links[link].from];
      reported.result.sent = sender ? static_cast<long>(sender->sent()) : 0;
      out[link] = reported;
    }
  }
  return out;
}

RunSummary summarize_run(const Scenario& scenario, const RunEnd& end, const AgentReports& reports,
                         const LiveGraph& live_graph, const std::vector<LinkResult>& links) {
  RunSummary out;
  nlohmann::json& keys = out.run_keys;
  keys = {{"mode", "run"},
          {"clock", to_string(end.clock)},
          {"status", end.status},
          {"run_id", end.run_id},
          {"telemetry_invalid", end.telemetry_invalid},
          {"telemetry_dropped", end.telemetry_dropped}};
  if (!end.error.empty()) keys["error"] = end.error;
  if (end.clock == Clock::kRealtime && end.start_wall_ns > 0) keys["start_wall_time"] = end.start_wall_ns * 1e-9;
  add_report_keys(reports, end.control_rejected, keys, out.warnings);
  out.additions = clock_summary(scenario, end.clocks, end.probed, links, out.warnings);
  add_sender_keys(end, out.additions);
  keys["telemetry_gaps"] = gap_keys(scenario, end, out.warnings);
  keys["live_graph"] = live_graph.to_json();
  keys["coordinator_gap"] = nullptr;
  if (end.resumed_at) {
    // What this coordinator never saw: from t = 0 to the step before its first record.
    keys["coordinator_gap"] = {0.0, (*end.resumed_at - 1) * scenario.dt};
    out.warnings.push_back("this coordinator was restarted mid-run: it recorded from t = " +
                           std::to_string(*end.resumed_at * scenario.dt) + " s on");
  }
  keys["warnings"] = out.warnings;
  return out;
}

}  // namespace tasksync
