#pragma once
// The coordinator's side of the operator (docs/operator.md): each text frame of the live page's
// WebSocket, {"type":"operator","target":[x,y(,z)],"active":true|false}, is parsed and checked
// here and becomes a RunControlMsg OPERATOR for the leader, which applies the operator's link model
// and the limits. A scripted operator (operator.script) feeds its frames through the same parse.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

enum class FrameReject {
  kMalformed,       ///< not JSON (a number beyond double's range included), or not an object
  kWrongType,       ///< "type" is not "operator"
  kBadActive,       ///< "active" missing or not a boolean
  kWrongDimension,  ///< "target" is not a list of m numbers
  kCount
};
const char* to_string(FrameReject reason);

class OperatorConsole {
 public:
  explicit OperatorConsole(const Scenario& scenario);

  /// One frame, stamped `send_time` [s] and `wall_ns` [ns, CLOCK_REALTIME]: the command to
  /// publish, or nothing (the frame is counted as rejected). Inactive frames need no target.
  std::optional<OperatorCommand> parse(std::string_view frame, double send_time, std::int64_t wall_ns);
  long frames() const { return frames_; }
  long rejected(FrameReject reason) const { return rejected_[static_cast<std::size_t>(reason)]; }
  /// summary.json `operator.frames` and `operator.frames_rejected` (by reason).
  nlohmann::json summary() const;

 private:
  int task_dim_;
  long frames_ = 0, seq_ = 0;
  std::array<long, static_cast<std::size_t>(FrameReject::kCount)> rejected_{};
  VecX last_target_;  ///< sent with a release, so that every command carries m numbers
};

}  // namespace tasksync
