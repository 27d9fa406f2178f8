#include "tasksync/netem/jitter_buffer.hpp"

namespace tasksync::netem {

void check(const JitterBufferOptions& b) {
  if (!(b.playout_delay >= 0.0)) throw FieldError("playout_delay", "expected a delay >= 0");
  if (!(b.max_age > 0.0)) throw FieldError("max_age", "expected a positive age [s]");
  if (!(b.window > 0.0)) throw FieldError("window", "expected a positive window [s]");
  // |dP/dt| < 1 keeps dT^/dt < 1 (eq. 22).
  if (!(b.max_rate > 0.0 && b.max_rate < 1.0)) throw FieldError("max_rate", "expected a rate in (0, 1) (eq. 22)");
  if (b.arrival_order && (b.interpolate || b.playout_delay > 0.0 || b.adaptive)) {
    throw FieldError("arrival_order", "arrival_order plays samples as they come: no playout_delay, no interpolate");
  }
  if (b.interpolate && !(b.playout_delay > 0.0 || b.adaptive)) {
    throw FieldError("interpolate", "interpolation needs a playout_delay > 0 or adaptive playout");
  }
}

}  // namespace tasksync::netem
