#pragma once
// Why a run-control message was dropped (ControlValidator, docs/reliability.md): the run
// protocol's reasons, counted in RejectCounts and reported in summary.json's `rejected.control`.

namespace tasksync {

/// Why a run-control message (RunControlMsg) was dropped.
enum class ControlReject {
  kOversized,       ///< more bytes than the size cap: not parsed
  kMalformed,       ///< does not parse as RunControlMsg
  kUnknownKind,     ///< no kind of the run protocol
  kWrongRun,        ///< another run id
  kWrongSender,     ///< a coordinator's kind not keyed 0 (OPERATOR: its leader), or an agent's keyed 0
  kUnknownSender,   ///< an agent's kind keyed by no agent of the scenario
  kSenderMismatch,  ///< an agent's kind whose agent field differs from the envelope key
  kBadField,        ///< a field out of range for the kind (e.g. a negative start time)
  kCount
};

/// The reason's name in summary.json and in logs, e.g. "wrong_run".
const char* to_string(ControlReject reason);
/// What the reason means, in a few words, for logs.
const char* describe(ControlReject reason);

}  // namespace tasksync
