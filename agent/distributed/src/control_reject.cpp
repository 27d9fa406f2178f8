#include "tasksync/distributed/control_reject.hpp"

namespace tasksync {

const char* to_string(ControlReject reason) {
  switch (reason) {
    case ControlReject::kOversized: return "oversized";
    case ControlReject::kMalformed: return "malformed";
    case ControlReject::kUnknownKind: return "unknown_kind";
    case ControlReject::kWrongRun: return "wrong_run";
    case ControlReject::kWrongSender: return "wrong_sender";
    case ControlReject::kUnknownSender: return "unknown_sender";
    case ControlReject::kSenderMismatch: return "sender_mismatch";
    case ControlReject::kBadField: return "bad_field";
    case ControlReject::kCount: break;
  }
  return "?";
}

const char* describe(ControlReject reason) {
  switch (reason) {
    case ControlReject::kOversized: return "larger than the size cap, not parsed";
    case ControlReject::kMalformed: return "does not parse";
    case ControlReject::kUnknownKind: return "no kind of the run protocol";
    case ControlReject::kWrongRun: return "for another run id";
    case ControlReject::kWrongSender: return "a coordinator's kind not keyed 0 (an operator command: not keyed by its leader), or an agent's keyed 0";
    case ControlReject::kUnknownSender: return "the key is no agent of the scenario";
    case ControlReject::kSenderMismatch: return "names another agent than its key";
    case ControlReject::kBadField: return "a field out of range for its kind";
    case ControlReject::kCount: break;
  }
  return "?";
}

}  // namespace tasksync
