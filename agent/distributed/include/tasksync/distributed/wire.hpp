#pragma once
// Protobuf encoding of what crosses the network (proto/tasksync.proto). Received outputs and
// run-control messages are decoded and validated by input_validator.hpp; telemetry by
// parse_telemetry and decode_step here. Protobuf itself accepts wrong sizes, non-finite numbers
// and unknown agents: the checks are ours.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tasksync.pb.h"
#include "tasksync/runtime/agent_node.hpp"
#include "tasksync/transport/transport.hpp"

namespace tasksync::wire {

/// Reused buffers, so that encoding in the control step does not allocate once warm.
struct Codec {
  OutputBatchMsg outputs;
  TelemetryMsg telemetry;
  std::vector<std::uint8_t> buffer;
};

/// The longest encoding of an AgentOutputMsg of task dimension m: 41 + 16 m bytes (every varint at
/// its longest, r and X packed), the heard list, and with a shared reference its m + 2 numbers
/// (packed: tag, length, 8 (m + 2)).
constexpr std::size_t max_output_bytes(int task_dim, bool shares_reference) {
  return 41 + 16 * static_cast<std::size_t>(task_dim) + 2 + 5 * static_cast<std::size_t>(kMaxIncomingLinks) +
         (shares_reference ? 2 + 8 * static_cast<std::size_t>(task_dim + 2) : 0);
}
/// The longest encoding of an OutputBatchMsg of `samples` outputs: each with its tag and length.
constexpr std::size_t max_batch_bytes(int task_dim, bool shares_reference, int samples) {
  return static_cast<std::size_t>(samples) * (max_output_bytes(task_dim, shares_reference) + 3);
}

/// Appends one output to the batch being built in `codec`.
void append_output(const OutputSample& sample, Codec& codec);
/// Outputs appended since the last encode_outputs().
int output_batch_size(const Codec& codec);
/// Serializes the batch, every sample stamped `wall_send_ns` (when it is published), and starts a
/// new one.
std::span<const std::uint8_t> encode_outputs(std::int64_t wall_send_ns, Codec& codec);
/// One output alone, as a batch of one (real time); no batch may be under way in `codec`.
std::span<const std::uint8_t> encode_output(const OutputSample& sample, std::int64_t wall_send_ns, Codec& codec);

/// Steps of telemetry per DDS sample: 20 ms of delay to the coordinator's view, 20x fewer samples.
inline constexpr int kStepsPerTelemetryBatch = 20;

/// Appends one step to the telemetry batch being built in `codec`.
void append_step(const tasksync::StepTelemetry& step, Codec& codec);
/// Steps appended since the last encode_batch().
int batch_size(const Codec& codec);
/// Serializes the batch and starts a new one.
std::span<const std::uint8_t> encode_batch(Codec& codec);
std::span<const std::uint8_t> encode_report(const AgentReportMsg& report, Codec& codec);
/// Parses TelemetryMsg into codec.telemetry (a batch or a report). @return false if it does not parse.
bool parse_telemetry(std::span<const std::uint8_t> bytes, Codec& codec);
/// Copies one step of a parsed batch, checked against the scenario's agent (sizes, finite numbers,
/// step range; `graph` is the scenario's). @return false when it does not fit.
bool decode_step(const wire::StepTelemetryMsg& message, const Scenario& scenario, const CommunicationGraph& graph,
                 tasksync::StepTelemetry& out);

/// An operator command to and from the wire (RunControlMsg OPERATOR). get_command checks sizes and
/// the send time; a non-finite target passes, for the leader to drop and count.
void put_command(const tasksync::OperatorCommand& command, wire::OperatorCommandMsg& out);
bool get_command(const wire::OperatorCommandMsg& message, int task_dim, tasksync::OperatorCommand& out);
/// The leader's operator step in its telemetry.
void put_operator_step(const OperatorReceipt& receipt, const tasksync::OperatorCounts& counts,
                       wire::OperatorStepMsg& out);

std::vector<std::uint8_t> encode_control(const RunControlMsg& control);
/// The envelope key of a coordinator's message on the control topic: 0, but an operator command
/// is keyed by its leader's id, an instance of its own. The topic keeps the newest sample per key
/// (transient-local, keep-last 1), and that of key 0 must stay START (or STOP) for an agent that
/// joins late, while the operator's commands keep coming.
std::uint32_t control_key(const RunControlMsg& control);
bool decode_control(std::span<const std::uint8_t> bytes, RunControlMsg& control);

/// Writes `counts` as {reason: count} into a report's map field (read back with add_named).
template <typename Reason>
void put_counts(const RejectCounts<Reason>& counts, google::protobuf::Map<std::string, std::uint64_t>& out) {
  for (std::size_t i = 0; i < RejectCounts<Reason>::kReasons; ++i) {
    const auto reason = static_cast<Reason>(i);
    out[to_string(reason)] = static_cast<std::uint64_t>(counts[reason]);
  }
}

/// One incoming link as its receiver's report carries it: the link's statistics (`sent` is the
/// sender's to report, so it stays out) and what the middleware counted of the sender.
struct LinkReport {
  LinkResult result;
  transport::SenderCounters sender;
};
void put_link(const LinkReport& link, wire::LinkStatsMsg& out);
LinkReport get_link(const wire::LinkStatsMsg& stats);

/// The runtime's enums to and from the wire's (the values agree: static_asserts in wire.cpp).
wire::StepStatusMsg to_wire(tasksync::StepStatus status);
tasksync::StepStatus from_wire(wire::StepStatusMsg status);
wire::LinkEventMsg::Kind to_wire(tasksync::LinkEvent::Kind kind);
tasksync::LinkEvent::Kind from_wire(wire::LinkEventMsg::Kind kind);
wire::LinkEventMsg::Cause to_wire(DropCause cause);
DropCause from_wire(wire::LinkEventMsg::Cause cause);

/// The scenario index of agent `id`, or -1.
int agent_index(const Scenario& scenario, std::uint32_t id);

}  // namespace tasksync::wire
