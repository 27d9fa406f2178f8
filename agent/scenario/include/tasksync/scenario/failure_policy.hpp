#pragma once
// What an agent does when a neighbour falls silent: the scenario's `failure` block
// (docs/reliability.md). LinkHealth (the runtime) applies it per incoming link.

#include "tasksync/netem/field_error.hpp"

namespace tasksync {

/// The scenario's `failure` block [s].
struct FailurePolicy {
  /// Staleness the last value holds through; beyond it the edge fades (a missed deadline). Also
  /// the longest gap the delay operator interpolates across, and the DDS deadline of outputs.
  double deadline = 0.05;
  double fade = 0.25;             ///< the weight's ramp 1 -> 0 (and back on re-admission)
  double drop_after = 0.5;        ///< staleness that drops the edge without DDS's verdict
  double readmit_after = 0.1;     ///< fresh, alive and heard this long before re-admission
  double liveliness_lease = 0.25;  ///< DDS liveliness lease of the output writers (AUTOMATIC)
  /// A joining agent stays out of the graph (tracking alone) until its tracking error |X - Xd|
  /// is below this [m]: an arm far from its path would pull its neighbours off theirs.
  double rejoin_tracking_error = 0.01;

  /// Every value > 0, a deadline of at least one control step `dt`, and drop_after beyond the
  /// deadline. @throws FieldError naming the field.
  void check(double dt) const;
};

template <class Keys>
void describe(Keys& k, FailurePolicy& f) {
  k.optional("deadline", f.deadline);
  k.optional("fade", f.fade);
  k.optional("drop_after", f.drop_after);
  k.optional("readmit_after", f.readmit_after);
  k.optional("liveliness_lease", f.liveliness_lease);
  k.optional("rejoin_tracking_error", f.rejoin_tracking_error);  // [m]
}

}  // namespace tasksync
