#include "tasksync/scenario/failure_policy.hpp"

#include <string>

namespace tasksync {

void FailurePolicy::check(double dt) const {
  const std::pair<const char*, double> values[] = {{"deadline", deadline},
                                                   {"fade", fade},
                                                   {"drop_after", drop_after},
                                                   {"readmit_after", readmit_after},
                                                   {"liveliness_lease", liveliness_lease},
                                                   {"rejoin_tracking_error", rejoin_tracking_error}};
  for (const auto& [field, value] : values) {
    if (!(value > 0.0)) throw FieldError(field, "expected a positive number, got " + std::to_string(value));
  }
  if (deadline < dt) throw FieldError("deadline", "expected at least dt (" + std::to_string(dt) + " s)");
  if (drop_after <= deadline) {
    throw FieldError("drop_after", "expected drop_after > deadline (" + std::to_string(drop_after) + " <= " +
                                       std::to_string(deadline) + ")");
  }
}

}  // namespace tasksync
