#pragma once
// Protobuf encoding of what crosses the network (proto/tasksync.proto). Decoding validates: a
// message that parses but carries wrong sizes, non-finite numbers or unknown agents is invalid
// (Protobuf itself accepts all of those).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "tasksync.pb.h"
#include "tasksync/runtime/agent_node.hpp"

namespace tasksync::wire {

/// Reused buffers, so that encoding in the control step does not allocate once warm.
struct Codec {
  AgentOutput output;
  Telemetry telemetry;
  std::vector<std::uint8_t> buffer;
};

std::span<const std::uint8_t> encode_output(const OutputSample& sample, std::int64_t wall_send_ns, Codec& codec);
/// @return false when the bytes do not parse or the sample is not valid for task dimension m.
bool decode_output(std::span<const std::uint8_t> bytes, int task_dim, Codec& codec, OutputSample& out,
                   std::int64_t* wall_send_ns = nullptr);

std::span<const std::uint8_t> encode_step(const tasksync::StepTelemetry& step, Codec& codec);
std::span<const std::uint8_t> encode_report(const AgentReport& report, Codec& codec);
/// Parses Telemetry; for a step, `step` is filled and checked against the scenario's agent.
/// @return false when the bytes do not parse or a step does not fit the scenario.
bool decode_telemetry(std::span<const std::uint8_t> bytes, const Scenario& scenario, Codec& codec,
                      tasksync::StepTelemetry& step);

std::vector<std::uint8_t> encode_control(const RunControl& control);
bool decode_control(std::span<const std::uint8_t> bytes, RunControl& control);

/// The scenario index of agent `id`, or -1.
int agent_index(const Scenario& scenario, std::uint32_t id);

}  // namespace tasksync::wire
