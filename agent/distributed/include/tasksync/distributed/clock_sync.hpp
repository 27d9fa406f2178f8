#pragma once
// Clock offset of each agent's host against the coordinator's, estimated NTP-style over the
// control topic between READY and START (RFC 5905, section 8: on-wire protocol, clock filter).
// Cross-host stamps (START's t = 0, AgentOutputMsg.wall_send_ns) are CLOCK_REALTIME: the estimate
// says how far the hosts disagree, so that measured one-way latencies can be corrected or flagged.

#include <chrono>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "tasksync.pb.h"
#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/runtime/run_recorder.hpp"
#include "tasksync/transport/transport.hpp"

namespace tasksync {

/// One probe/reply exchange, CLOCK_REALTIME [ns]: t1 probe sent and t4 reply received on the
/// coordinator's clock, t2 probe taken and t3 reply sent on the agent's.
struct ClockExchange {
  std::int64_t t1 = 0, t2 = 0, t3 = 0, t4 = 0;
  /// ((t2 - t1) + (t3 - t4)) / 2 [s]: the agent's clock minus the coordinator's. Exact when both
  /// legs take equally long; wrong by at most round_trip() / 2 otherwise.
  double offset() const;
  /// (t4 - t1) - (t3 - t2) [s]: the round trip without the agent's turnaround.
  double round_trip() const;
};

/// The exchange with the smallest round trip is kept: its error bound, round_trip / 2, is the
/// tightest (NTP's clock filter). NaN before any exchange.
struct ClockEstimate {
  double offset = std::numeric_limits<double>::quiet_NaN();      ///< agent minus coordinator [s]
  double round_trip = std::numeric_limits<double>::quiet_NaN();  ///< of the kept exchange [s]
  int exchanges = 0;
  void add(const ClockExchange& exchange);
};

/// Probe and reply timing of the coordinator's side.
struct ClockProbeOptions {
  int rounds = 8;  ///< exchanges per agent
  /// Wait for one reply; an agent that misses two in a row is not probed further.
  std::chrono::milliseconds reply_timeout{250};
};

/// Coordinator side: probes agents `ids` one exchange at a time (the control topic keeps one
/// sample per sender), round-robin, `options.rounds` times each. Returns one estimate per id, in
/// order; an agent that never replied has exchanges == 0. Replies pass `validator` (which
/// counts what it drops) like every other run-control message.
std::vector<ClockEstimate> probe_clocks(transport::Transport& net, const std::string& run_id,
                                        wire::ControlValidator& validator, const std::vector<std::uint32_t>& ids,
                                        const ClockProbeOptions& options = {});

/// Share of a one-way latency that a clock offset may reach before it is flagged.
inline constexpr double kClockOffsetWarnFraction = 0.1;

/// Whether `estimate` makes one-way latencies of about `latency` [s] untrustworthy: the offset is
/// real (beyond its error bound, round_trip / 2; on one host it never is) and above
/// kClockOffsetWarnFraction of the latency. False when either is unknown (NaN).
bool clock_offset_suspect(const ClockEstimate& estimate, double latency);

/// summary.json's clock keys (docs/deploy.md, Clocks), `clocks` and `links` in scenario order of
/// agents and links: per agent its offset against the coordinator and whether it spoils the
/// publish-to-take latencies its links' receivers measured (clock_offset_suspect against their
/// median); per link those latencies corrected by the offsets of its two ends. `warnings` gets the flagged agents and,
/// when `probed` (the exchange took place: not in a run that failed before START), the agents
/// that never answered.
SummaryAdditions clock_summary(const Scenario& scenario, const std::vector<ClockEstimate>& clocks, bool probed,
                               const std::vector<LinkResult>& links, std::vector<std::string>& warnings);

/// Agent side: the reply to `probe` (a CLOCK_PROBE for this agent), taken at `t2_ns` and sent at
/// `t3_ns` (CLOCK_REALTIME).
wire::RunControlMsg clock_reply(const wire::RunControlMsg& probe, std::int64_t t2_ns, std::int64_t t3_ns);

}  // namespace tasksync
