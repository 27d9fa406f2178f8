#pragma once
// A human operator driving one agent, the leader (the paper's future work, Section VII: a human in
// the closed loop). The operator's commands reach the leader through a link model like any r_j;
// within the configured limits the leader turns what arrives into a desired trajectory Xd(t) with
// Xd' and Xd'' (what eq. 5-9 need; target mode), or into a force on its end effector, a spring
// from the pointer (force mode). The followers hear of the operator only through the graph.
// Every choice the paper leaves open is listed in docs/operator.md.

#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "tasksync/netem/link_model.hpp"
#include "tasksync/scenario/operator_spec.hpp"

namespace tasksync {

/// What the leader did with the command it applied at one control step: a row of operator.csv.
struct OperatorReceipt {
  bool applied = false;    ///< false: no command took effect this step
  long seq = 0;
  bool active = false;
  double send_time = 0.0;  ///< [s]
  std::int64_t wall_send_ns = 0;
  VecX target;             ///< as received [m]
  VecX applied_target;     ///< after clamping to the workspace [m]
  bool clamped = false;       ///< the target lay outside the workspace
  bool rate_limited = false;  ///< the target moved faster than the speed limit
  /// Real-time clock: CLOCK_REALTIME when the leader applied it [ns] (operator-to-leader latency =
  /// this - wall_send_ns); 0 otherwise.
  std::int64_t wall_applied_ns = 0;
};

/// The leader's account of the operator's commands over the run (summary.json `operator`).
struct OperatorCounts {
  long received = 0;       ///< filed from the transport (or read from the trace)
  long lost = 0;           ///< lost by the link model
  long applied = 0;        ///< took effect
  long nonfinite = 0;      ///< dropped: NaN or infinite target
  long flood = 0;          ///< dropped: more than one per control step, or faster than `rate`
  long clamped = 0;        ///< applied, clamped into the workspace
  long rate_limited = 0;   ///< applied, its move slowed to the speed limit
};

/// One row of operator.csv (its header: operator_csv_header; %.17g: a replay reads back the
/// same doubles).
std::string operator_csv_row(long step, double t, const OperatorReceipt& receipt);

/// The leader's operator input: the link queue, the checks, and the reference filter.
class OperatorInput {
 public:
  /// Replays spec.trace_rows when spec.trace is set. The spec must outlive the input.
  OperatorInput(const OperatorSpec& spec, double dt);

  /// A command from the transport: the link model decides when (or whether) it arrives. Ignored
  /// while replaying a trace.
  void file(const OperatorCommand& command);
  /// Xd, Xd', Xd'' at step k, t = k dt, from the nominal trajectory's sample and what arrived by
  /// t (force mode: the nominal ones); `receipt` says what was applied. Steps must come in order,
  /// once each.
  TrajectorySample desired(long k, const TrajectorySample& nominal, OperatorReceipt& receipt);
  /// Force mode: the operator's force on the end effector at X, X' over the step desired() began
  /// [N]; zero while not held (and in target mode).
  VecX force(const VecX& x, const VecX& xdot) const;
  const OperatorCounts& counts() const { return counts_; }
  bool replaying() const { return replaying_; }
  /// The operator holds the leader: Xd is anchored in the task frame, not relative to the nominal.
  bool holding() const { return active_; }

 private:
  struct Pending {
    double due;
    OperatorCommand command;
  };
  /// The newest command due by step k into `receipt`, the others counted as floods.
  bool take_due(long k, OperatorReceipt& receipt);
  void apply(long k, const TrajectorySample& nominal, OperatorReceipt& receipt);
  /// Moves the pointer p one step towards the held target, at no more than `speed`.
  void step_point();

  const OperatorSpec& spec_;
  double dt_;
  netem::LinkModel link_;
  std::deque<Pending> pending_;  ///< filed, not yet due, in order of `due`
  std::size_t trace_next_ = 0;
  bool replaying_;
  OperatorCounts counts_;

  // Reference state.
  bool engaged_ = false;  ///< Xd differs from the nominal: commanded, or returning from a command
  bool active_ = false;   ///< the operator holds the leader
  long last_applied_step_ = -1;     ///< the step of the newest applied command (rate)
  long previous_applied_step_ = -1; ///< the one before it (the speed check)
  VecX target_;           ///< the applied target [m]
  VecX point_;            ///< the target rate-limited to `speed` [m]
  VecX point_dot_;        ///< its rate over the step [m/s] (force mode's damping)
  VecX x_, xdot_;         ///< Xd and Xd' at the step [m], [m/s]; integrated while held
  VecX offset_, offset_dot_;  ///< Xd - nominal Xd and its rate, integrated while returning
};

}  // namespace tasksync
