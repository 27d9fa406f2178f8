#pragma once
// The gate between the network and the processes: every received agent output and run-control
// message is checked here before anything uses it (docs/reliability.md, "Wire input
// validation"). What fails a check is dropped, counted by reason and logged at a limited rate;
// the agent node, and so the controller, only ever sees samples that passed. The DDS sinks of
// the agent and the coordinator and the fuzz target (tests/fuzz) all go through these classes.

#include <cstdint>
#include <cstdio>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "tasksync/distributed/wire.hpp"
#include "tasksync/runtime/reject_counts.hpp"

namespace tasksync::wire {

/// Bytes an AgentOutput of task dimension m may take: its longest valid encoding
/// (max_output_bytes) plus 64 bytes for fields a later version may add.
std::size_t output_size_cap(int task_dim);
/// Bytes a RunControl may take (ids and reasons are short strings).
inline constexpr std::size_t kControlSizeCap = 1024;

struct OutputVerdict {
  int slot = -1;                       ///< incoming link (AgentNode slot); -1: no in-neighbour's key
  std::optional<SampleReject> reject;  ///< why it was dropped; empty: accepted
  bool accepted() const { return !reject; }
};

/// Checks the outputs arriving at one agent, per incoming link: known sender that is a
/// neighbour on this link, size cap before parsing, the task dimension, finite values within
/// wire.max_abs_value, a positive wall stamp, a step within the run and within reach of this
/// agent's own step, step and send time after the link's last accepted sample, and send time =
/// step * dt.
class OutputValidator {
 public:
  /// @param node the receiving agent (its incoming links give the slots). The scenario and the
  ///        node must outlive the validator.
  /// @param log where drops are logged, at a limited rate; nullptr: counted only
  OutputValidator(const Scenario& scenario, const AgentNode& node, std::FILE* log = stderr);

  /// Checks one message received with envelope key `key` while the receiver is at step
  /// `receiver_step` (AgentNode::step()). On acceptance fills `out` and `wall_send_ns` and makes
  /// the sample the link's newest; on a drop counts and maybe logs it and leaves `out` unusable.
  OutputVerdict check(std::uint32_t key, std::span<const std::uint8_t> bytes, long receiver_step,
                      OutputSample& out, std::int64_t& wall_send_ns);

  std::size_t size_cap() const { return size_cap_; }
  /// Drops on incoming link `slot`.
  const RejectCounts<SampleReject>& rejected(int slot) const { return links_[slot].rejected; }
  /// Drops keyed by no in-neighbour (unknown_sender, not_neighbour): no link to count them on.
  const RejectCounts<SampleReject>& rejected_unattributed() const { return unattributed_; }

 private:
  struct Link {
    std::uint32_t sender = 0;  ///< agent id
    long last_step = -1;       ///< newest accepted step; -1: none yet
    double last_send_time = -std::numeric_limits<double>::infinity();
    RejectCounts<SampleReject> rejected;
  };
  /// Every check after parsing; empty when the parsed message is acceptable on `link`.
  std::optional<SampleReject> check_fields(const Link& link, std::uint32_t key, long receiver_step) const;
  OutputVerdict drop(int slot, SampleReject reason, std::uint32_t key, std::size_t size);

  const Scenario& scenario_;
  std::string name_;  ///< "agent I", for the log
  std::FILE* log_file_;
  std::size_t size_cap_;
  int task_dim_;
  long max_lead_;  ///< steps a neighbour may be ahead of this agent (history_capacity)
  std::vector<Link> links_;
  RejectCounts<SampleReject> unattributed_;
  RejectLog<SampleReject> log_;
  AgentOutput message_;  ///< reused: parsing does not allocate once warm
};

/// Checks run-control messages of one run: size cap, parse, a known kind, the run id, and the
/// sender and fields each kind allows: READY and CLOCK_REPLY from agent I keyed I; START, STOP
/// and CLOCK_PROBE from the coordinator, key 0; clock stamps positive; under the real-time
/// clock START must name t = 0 in wall time. A new kind must get its rule here, else it is
/// dropped as unknown_kind.
class ControlValidator {
 public:
  /// @param log_name prefix of the log lines ("agent 2", "coordinator")
  /// @param log where drops are logged, at a limited rate; nullptr: counted only
  ControlValidator(const Scenario& scenario, std::string run_id, bool realtime, std::string log_name,
                   std::FILE* log = stderr);

  /// @return true and fills `message` when it is acceptable; false when dropped (counted).
  bool check(std::uint32_t key, std::span<const std::uint8_t> bytes, RunControl& message);
  const RejectCounts<ControlReject>& rejected() const { return rejected_; }

 private:
  std::optional<ControlReject> check_fields(std::uint32_t key, const RunControl& message) const;

  const Scenario& scenario_;
  std::string run_id_;
  bool realtime_;
  std::string name_;
  std::FILE* log_file_;
  RejectCounts<ControlReject> rejected_;
  RejectLog<ControlReject> log_;
};

/// Writes `counts` as {reason: count} into a report's map field (read back with add_named).
template <typename Reason>
void put_counts(const RejectCounts<Reason>& counts, google::protobuf::Map<std::string, std::uint64_t>& out) {
  for (std::size_t i = 0; i < RejectCounts<Reason>::kReasons; ++i) {
    const auto reason = static_cast<Reason>(i);
    out[to_string(reason)] = static_cast<std::uint64_t>(counts[reason]);
  }
}

}  // namespace tasksync::wire
