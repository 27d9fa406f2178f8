#include "tasksync/runtime/reject_counts.hpp"

namespace tasksync {

const char* to_string(SampleReject reason) {
  switch (reason) {
    case SampleReject::kUnknownSender: return "unknown_sender";
    case SampleReject::kNotNeighbour: return "not_neighbour";
    case SampleReject::kOversized: return "oversized";
    case SampleReject::kMalformed: return "malformed";
    case SampleReject::kSenderMismatch: return "sender_mismatch";
    case SampleReject::kWrongDimension: return "wrong_dimension";
    case SampleReject::kNonFinite: return "non_finite";
    case SampleReject::kOutOfBound: return "out_of_bound";
    case SampleReject::kBadWallStamp: return "bad_wall_stamp";
    case SampleReject::kStepOutOfRange: return "step_out_of_range";
    case SampleReject::kStaleStep: return "stale_step";
    case SampleReject::kStaleSendTime: return "stale_send_time";
    case SampleReject::kTimeMismatch: return "time_mismatch";
    case SampleReject::kCount: break;
  }
  return "?";
}

const char* describe(SampleReject reason) {
  switch (reason) {
    case SampleReject::kUnknownSender: return "the key is no agent of the scenario";
    case SampleReject::kNotNeighbour: return "the sender has no link to this agent";
    case SampleReject::kOversized: return "larger than the size cap, not parsed";
    case SampleReject::kMalformed: return "does not parse";
    case SampleReject::kSenderMismatch: return "the payload names another sender than the key";
    case SampleReject::kWrongDimension: return "r or X is not of the task dimension (the reference of m + 2), or hears lists more than 16 ids";
    case SampleReject::kNonFinite: return "NaN or Inf in the send time, r, X or the reference";
    case SampleReject::kOutOfBound: return "a component of r, X or the reference exceeds wire.max_abs_value, or its h is outside [0, 1] or its tau after the send time";
    case SampleReject::kBadWallStamp: return "the wall stamp is not a positive CLOCK_REALTIME time";
    case SampleReject::kStepOutOfRange: return "step past the run's end or too far ahead of this agent";
    case SampleReject::kStaleStep: return "step not after the last accepted one";
    case SampleReject::kStaleSendTime: return "send time not after the last accepted one";
    case SampleReject::kTimeMismatch: return "send time is not step * dt";
    case SampleReject::kCount: break;
  }
  return "?";
}

}  // namespace tasksync
