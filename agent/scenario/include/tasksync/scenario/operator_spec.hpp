#pragma once
// The scenario's `operator` block (docs/operator.md): a human operator driving one agent, the
// leader (the paper's future work, Section VII), and the files a run replays from: a recorded
// operator.csv or a script of the live page's frames. The runtime's OperatorInput acts on it.

#include <cstdint>
#include <string>
#include <vector>

#include "tasksync/control/trajectory.hpp"
#include "tasksync/netem/field_error.hpp"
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

template <class Keys>
void describe(Keys& k, OperatorForce& f) {
  k.optional("stiffness", f.stiffness);
  k.optional("damping", f.damping);
  k.optional("max", f.max);
}

/// `operator.followers`: the leader's reference shared through the graph, so that the followers
/// follow the operator too (ReferenceRelay, docs/operator.md).
struct FollowerSharing {
  bool share = false;      ///< false: the followers track their nominal Xd (the paper's laws alone)
  double smoothing = 0.1;  ///< time constant of the followers' reference filter [s]
};

template <class Keys>
void describe(Keys& k, FollowerSharing& f) {
  k.optional("share", f.share);
  k.optional("smoothing", f.smoothing);
}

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
  /// The ranges, for control step `dt`: the filters are integrated at dt (semi-implicit Euler),
  /// so their time constants are 2 dt or more; at most one command per step. @throws FieldError
  /// naming the field (relative to the `operator` block).
  void check(double dt) const;
};

/// The `operator` block's keys. The leader is named by id, the link carries a seed of its own,
/// and the trace and script are files: the loader reads those.
template <class Keys>
void describe(Keys& k, OperatorSpec& op) {
  k.custom("agent");
  k.optional("mode", op.mode, {{"target", OperatorMode::kTarget}, {"force", OperatorMode::kForce}});
  k.optional("force", op.force);
  k.custom("link");
  k.block("limits", [&](auto& limits) {
    limits.optional("speed", op.speed);
    limits.optional("rate", op.rate);
    limits.block("workspace", [&](auto& box) {
      box.required("min", op.workspace_min);
      box.required("max", op.workspace_max);
    });
  });
  k.optional("smoothing", op.smoothing);
  k.optional("release", op.release);
  k.custom("trace");
  k.custom("script");
  k.optional("followers", op.followers);
}

/// operator.csv's header for a task space of `task_dim` axes (the rows: operator_csv_row).
std::string operator_csv_header(int task_dim);

/// The received commands of an operator.csv, by step. @throws std::runtime_error naming the file
/// and line on a malformed row.
std::vector<OperatorTraceRow> read_operator_trace(const std::string& file, int task_dim);

/// Reads "t FRAME" lines ('#' comments and blank lines skipped), t non-decreasing.
/// @throws std::runtime_error naming the file and line.
std::vector<ScriptedFrame> read_operator_script(const std::string& file);

}  // namespace tasksync
