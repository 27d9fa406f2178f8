#pragma once
// What the receiver of one directed link measured over the run: the one type for link
// statistics. IncomingLink::result() makes it, an agent process's report carries it
// (wire::put_link / wire::get_link), and RunMetrics writes it as summary.json's `links[]`
// (names and meanings: DESIGN.md, "Contract the user sees"; docs/reliability.md for `health`).
// What DDS counted of the sender is the transport's (transport::SenderCounters), beside it.

#include <algorithm>
#include <cmath>
#include <vector>

#include "tasksync/runtime/link_health.hpp"
#include "tasksync/runtime/reject_counts.hpp"

namespace tasksync {

struct LinkResult {
  /// Published by the sender: set by whoever knows it (the simulator, the coordinator).
  long sent = 0;
  long received = 0, late_dropped = 0, duplicates = 0;
  long reordered = 0;  ///< released after a sample sent later than it
  /// Dropped by input validation before use, by reason (summary.json: `invalid` is the total).
  RejectCounts<SampleReject> invalid;
  long lost() const { return std::max(0L, sent - received); }

  /// Release - send of every released sample [s]; negative: no sample.
  double delay_p50 = -1, delay_p99 = -1, delay_max = -1;
  /// Transport latency publish -> arrival [s] (arrival: the transport's stamp, in real time when
  /// DDS delivered the sample, not when the agent's step took it), receiver's clock minus
  /// sender's (a clock offset can make it negative); NaN: not measured (in process, or no
  /// report from the receiver).
  double latency_p50 = NAN, latency_p99 = NAN, latency_max = NAN;
  /// T^, the age of what the sync law used [s], and its largest rate dT^/dt (eq. 22 asks < 1).
  double effective_p50 = -1, effective_max = -1, effective_rate_max = 0;
  long gaps = 0;  ///< steps with nothing playable

  /// The link's failure handling (LinkHealth) over the run.
  struct Health {
    long deadline_missed = 0, recovered = 0, dropped = 0, readmitted = 0;
    double dropped_seconds = 0.0;
    std::vector<LinkEvent> events;  ///< the first LinkHealth::kMaxEvents
    long events_total = 0;
  } health;
};

}  // namespace tasksync
