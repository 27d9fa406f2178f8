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

#include "tasksync/control/trajectory.hpp"
#include "tasksync/netem/link_model.hpp"

namespace tasksync {

/// One command as the coordinator publishes it.
struct OperatorCommand {
  long seq = 0;                 ///< the coordinator's count, from 0 (orders the link model's draws)
  double send_time = 0.0;       ///< scenario time when sent [s]
  std::int64_t wall_send_ns = 0;  ///< CLOCK_REALTIME when sent (latency in real time) [ns]
  bool active = false;          ///< false: the operator let go
  VecX target;                  ///< pointer in the task frame [m], size m (ignored when !active)
};

/// A command of a recorded operator.csv, at the step the leader applied it.
struct OperatorTraceRow {
  long step = 0;
  OperatorCommand command;
};

/// One line of an operator script: a live page's frame and the scenario time to send it at [s].
struct ScriptedFrame {
  double t = 0.0;
  std::string frame;
};

/// What the operator's pointer does to the leader.
enum class OperatorMode {
  kTarget,  ///< sets its desired position Xd
  kForce,   ///< pulls its end effector: tau_ext = J^T F, F a spring-damper from the pointer
};

/// Force mode's coupling of the pointer p to the leader's end effector X:
/// F = stiffness (p - X) + damping (p' - X'), |F| <= max.
struct OperatorForce {
  double stiffness = 50.0;  ///< K_f [N/m]
  double damping = 10.0;    ///< D_f [N s/m]
  double max = 20.0;        ///< largest |F| [N]
};

/// `operator.followers`: the leader's reference shared through the graph, so that the followers
/// follow the operator too (ReferenceRelay, docs/operator.md).
struct FollowerSharing {
  bool share = false;      ///< false: the followers track their nominal Xd (the paper's laws alone)
  double smoothing = 0.1;  ///< time constant of the followers' reference filter [s]
};

struct OperatorSpec {
  int agent = -1;             ///< the leader's 0-based index in Scenario::agents; -1: no operator
  OperatorMode mode = OperatorMode::kTarget;
  OperatorForce force;        ///< force mode only
  netem::LinkModelSpec link;  ///< coordinator -> leader: delay T(t) and impairments
  double speed = 0.5;         ///< largest |Xd'| the operator may command [m/s]
  VecX workspace_min, workspace_max;  ///< the box targets are clamped into [m], size m
  double rate = 0.0;          ///< most commands per second the leader takes; 0: one per control step
  double smoothing = 0.1;     ///< time constant of the target filter [s]
  double release = 0.5;       ///< time constant of the return to the nominal Xd [s]
  std::string trace;          ///< operator.csv to replay (the leader's received commands); empty: live
  std::vector<OperatorTraceRow> trace_rows;  ///< its rows, read at load
  /// A scripted operator: frames the coordinator feeds through its console at their times, in
  /// place of the live page (tests, recorded traces).
  std::vector<ScriptedFrame> script;
  FollowerSharing followers;
  bool enabled() const { return agent >= 0; }
  /// Every agent publishes a reference (OutputSample::reference), of size m + 2.
  bool shares_reference() const { return enabled() && followers.share; }
};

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

/// operator.csv: the header, and one row per applied command (%.17g: a replay reads back the
/// same doubles).
std::string operator_csv_header(int task_dim);
std::string operator_csv_row(long step, double t, const OperatorReceipt& receipt);

/// The received commands of an operator.csv, by step. @throws std::runtime_error naming the file
/// and line on a malformed row.
std::vector<OperatorTraceRow> read_operator_trace(const std::string& file, int task_dim);

/// Reads "t FRAME" lines ('#' comments and blank lines skipped), t non-decreasing.
/// @throws std::runtime_error naming the file and line.
std::vector<ScriptedFrame> read_operator_script(const std::string& file);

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
