#pragma once
// The coordinator's side of the operator (docs/operator.md): each text frame of the live page's
// WebSocket, {"type":"operator","target":[x,y(,z)],"active":true|false}, is parsed and checked
// here and becomes a RunControlMsg OPERATOR for the leader, which applies the operator's link model
// and the limits. A scripted operator (operator.script) feeds its frames through the same parse.
// Commands go out at most at the leader's rate: a burst of frames costs DDS one command per
// period, the newest, and the ones it replaced are counted (superseded), never queued.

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
  /// Sends at most `limits.rate` commands per second, or one per control step when it is 0.
  explicit OperatorConsole(const Scenario& scenario);

  /// One frame: false if rejected (counted by reason). A valid one becomes the pending command,
  /// and one still pending is superseded. Inactive frames need no target.
  bool submit(std::string_view frame);
  /// The pending command once `send_time` [s] is a period past the previous one sent, stamped
  /// `send_time` and `wall_ns` [ns, CLOCK_REALTIME] and numbered; else nothing.
  std::optional<OperatorCommand> next(double send_time, std::int64_t wall_ns);
  long frames() const { return frames_; }
  long rejected(FrameReject reason) const { return rejected_[static_cast<std::size_t>(reason)]; }
  long superseded() const { return superseded_; }
  /// summary.json `operator.frames`, `frames_sent`, `frames_superseded` and `frames_rejected` (by
  /// reason).
  nlohmann::json summary() const;

 private:
  int task_dim_;
  double period_;  ///< between two commands sent [s]
  long frames_ = 0, seq_ = 0, superseded_ = 0;
  std::array<long, static_cast<std::size_t>(FrameReject::kCount)> rejected_{};
  VecX last_target_;  ///< sent with a release, so that every command carries m numbers
  std::optional<OperatorCommand> pending_;
  double last_sent_ = 0.0;  ///< send_time of command seq_ - 1
};

}  // namespace tasksync
