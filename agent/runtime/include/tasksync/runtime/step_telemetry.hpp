#pragma once
// One agent's state and signals at one control step, as the coordinator records them (the
// wire's StepTelemetryMsg): in `tasksync sim` straight from the AgentNode, in a run through the
// agent's telemetry.

#include "tasksync/control/task_space_controller.hpp"
#include "tasksync/plant/types.hpp"
#include "tasksync/runtime/operator_input.hpp"
#include "tasksync/runtime/output_sample.hpp"

namespace tasksync {

/// One number per incoming link.
using VecLinks = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxIncomingLinks, 1>;

/// Everything the coordinator records of one agent at one control step.
struct StepTelemetry {
  int agent = 0;
  long step = 0;
  double t = 0.0;
  StepStatus status = StepStatus::kOk;
  VecX x, xd, r, tau;
  VecQ q, jt_tau;
  VecP theta_hat;
  double det_jjt = 0.0;
  VecLinks effective_delay;  ///< per incoming link: T^, the age of what tau used [s]; NaN: gap
  VecLinks link_weight;      ///< per incoming link: the edge's weight in tau (LinkHealth)
  /// The operator's leader only: the command applied at this step (if any), and the counts so far.
  bool has_operator = false;
  OperatorReceipt operator_receipt;
  OperatorCounts operator_counts;
  /// False: a placeholder for a step the coordinator never got from this agent (it was down);
  /// only agent, step, t and xd are set.
  bool present = true;
};

}  // namespace tasksync
