#pragma once
// The gate between the network and the processes: every received agent output and run-control
// message is checked here before anything uses it (docs/reliability.md, "Wire input
// validation"). What fails a check is dropped, counted by reason and logged at a limited rate;
// the agent node, and so the controller, only ever sees samples that passed. The DDS sinks of
// the agent and the coordinator and the fuzz target (tests/fuzz) all go through these classes.

#include <array>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <span>
#include <string>

#include "tasksync/distributed/control_reject.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/runtime/reject_counts.hpp"

namespace tasksync::wire {

/// Bytes an OutputBatchMsg of task dimension m may take: the longest valid encoding of a full batch
/// (max_batch_bytes of kMaxOutputBatch samples) plus 64 bytes for fields a later version may add.
std::size_t output_size_cap(int task_dim, bool shares_reference);
/// Bytes a RunControlMsg may take (ids and reasons are short strings).
inline constexpr std::size_t kControlSizeCap = 1024;

/// What became of one message (an OutputBatchMsg): dropped whole before its samples are looked at,
/// or sample by sample.
struct OutputVerdict {
  int slot = -1;                       ///< incoming link (AgentNode::links()); -1: no in-neighbour's key
  int filed = 0;                       ///< samples accepted and filed on the link
  int dropped = 0;                     ///< drops counted: 1 for the whole message, or one per sample
  std::optional<SampleReject> reject;  ///< why the last drop was dropped; empty: all accepted
  bool accepted() const { return !reject; }
};

/// One accepted sample as decoded, and the wall stamp it carried.
struct AcceptedOutput {
  OutputSample sample;
  std::int64_t wall_send_ns = 0;
};

/// The gate in front of one agent's node: checks each arriving message against the incoming link
/// its envelope key names (known sender that is a neighbour, size cap before parsing, 1 to
/// kMaxOutputBatch samples), then each sample in it (the sender, the task dimension, finite
/// values within wire.max_abs_value, a positive wall stamp, a step within the run and within
/// reach of this agent's own step, step and send time after the link's newest sample, and send
/// time = step * dt), and files what passes into the node, in order. Per-link state (newest
/// sample, drops by reason, latency) lives on the node's IncomingLink; the validator keeps only
/// what belongs to no link.
class OutputValidator {
 public:
  /// @param node the receiving agent. The scenario and the node must outlive the validator.
  /// @param log where drops are logged, at a limited rate; nullptr: counted only
  OutputValidator(const Scenario& scenario, AgentNode& node, std::FILE* log = stderr);

  /// Checks one message received with envelope key `key` that arrived at `arrival_ns`
  /// (CLOCK_REALTIME, the transport's arrival stamp). Each accepted sample is filed on its link
  /// (AgentNode::receive) with its publish-to-arrival latency, and accepted() holds it as decoded.
  /// Each drop is counted on the link (IncomingLink::reject), or as unattributed when the key
  /// names no in-neighbour, and maybe logged.
  OutputVerdict admit(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns);

  /// The samples the last admit() accepted, in order.
  std::span<const AcceptedOutput> accepted() const { return std::span(accepted_).first(accepted_count_); }
  std::size_t size_cap() const { return size_cap_; }
  /// Drops keyed by no in-neighbour (unknown_sender, not_neighbour): no link to count them on.
  const RejectCounts<SampleReject>& rejected_unattributed() const { return unattributed_; }

 private:
  /// Every check of one parsed sample; empty when it is acceptable on `link`.
  std::optional<SampleReject> check_fields(const AgentOutputMsg& m, const IncomingLink& link, std::uint32_t key) const;
  /// Counts and maybe logs one drop, into `verdict`.
  void drop(OutputVerdict& verdict, SampleReject reason, std::uint32_t key, std::size_t size);

  const Scenario& scenario_;
  AgentNode& node_;
  std::FILE* log_file_;
  std::size_t size_cap_;
  int task_dim_;
  int reference_size_;  ///< m + 2 with operator.followers.share, else 0
  RejectCounts<SampleReject> unattributed_;
  RejectLog<SampleReject> log_;
  OutputBatchMsg message_;  ///< reused: parsing does not allocate once warm
  std::array<AcceptedOutput, kMaxOutputBatch> accepted_;
  std::size_t accepted_count_ = 0;
};

/// Checks run-control messages of one run: size cap, parse, a known kind, the run id, and the
/// sender and fields each kind allows: READY and CLOCK_REPLY from agent I keyed I; START, STOP
/// and CLOCK_PROBE from the coordinator, key 0; OPERATOR from the coordinator to the leader,
/// keyed by the leader's id (wire::control_key); clock stamps positive; under the real-time
/// clock START must name t = 0 in wall time. A new kind must get its rule here, else it is
/// dropped as unknown_kind.
class ControlValidator {
 public:
  /// @param log where drops are logged (the log line names the process), at a limited rate;
  ///        nullptr: counted only
  ControlValidator(const Scenario& scenario, std::string run_id, bool realtime, std::FILE* log = stderr);

  /// @return true and fills `message` when it is acceptable; false when dropped (counted).
  bool check(std::uint32_t key, std::span<const std::uint8_t> bytes, RunControlMsg& message);
  const RejectCounts<ControlReject>& rejected() const { return rejected_; }

 private:
  std::optional<ControlReject> check_fields(std::uint32_t key, const RunControlMsg& message) const;

  const Scenario& scenario_;
  std::string run_id_;
  bool realtime_;
  std::FILE* log_file_;
  RejectCounts<ControlReject> rejected_;
  RejectLog<ControlReject> log_;
};

}  // namespace tasksync::wire
