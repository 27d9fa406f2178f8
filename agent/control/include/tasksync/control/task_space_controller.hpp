#pragma once
// Adaptive passivity-based task-space tracking controller (paper eq. 5-9, and eq. 20-21 for
// redundant arms). Pure computation over explicit state: no clocks, no transport.

#include "tasksync/control/regressor.hpp"
#include "tasksync/control/subtask.hpp"
#include "tasksync/control/trajectory.hpp"
#include "tasksync/plant/arm_model.hpp"
#include "tasksync/plant/arm_state.hpp"

namespace tasksync {

/// Constant gains of one agent's controller.
struct ControllerGains {
  VecQ kt;         ///< K_t diagonal, size n [N m s/rad]
  VecX lambda;     ///< Lambda diagonal, size m [1/s]
  VecX kj;         ///< K_J diagonal, size m [N/m]
  VecP gamma_inv;  ///< Gamma^-1 diagonal, size p
  std::vector<Subtask> subtasks;  ///< the null-space terms, summed (eq. 20-21)
};

/// Mutable state: the estimate Theta_hat and every signal of the current step, kept for the
/// torque, the adaptive law and telemetry.
struct ControllerState {
  VecP theta_hat;  ///< Theta_hat, size p
  // Signals at the current step t_k (sizes: X-like m, q-like n).
  VecX x, x_tilde, x_tilde_dot, r;
  MatXQ j;
  double det_jjt = 0.0;  ///< det(J J^T), the paper's manipulability measure (Fig. 4)
  VecQ v, a, s, psi, subtask_error;
  MatQP y;
  VecX tau;     ///< synchronizing control tau, size m
  VecQ jt_tau;  ///< J^T tau, size n [N m] (Fig. 9b)
  VecQ u;       ///< applied torque, size n [N m]
};

enum class StepStatus {
  kOk,
  kSingular,   ///< det(J J^T) below kMinDetJJt: the task-space law is undefined here
  kNonFinite,  ///< a NaN or Inf appeared (diverged state or bad input)
};

/// Smallest det(J J^T) at which the controller still inverts J J^T.
inline constexpr double kMinDetJJt = 1e-12;

class TaskSpaceController {
 public:
  /// Model and regressor must outlive the controller.
  /// @throws std::invalid_argument when a gain has the wrong size or is not positive.
  TaskSpaceController(const ArmModel& model, const Regressor& regressor, ControllerGains gains);

  const ControllerGains& gains() const { return gains_; }
  const ArmModel& model() const { return model_; }
  const Regressor& regressor() const { return regressor_; }

  /// A state with Theta_hat(0) = theta_hat0 (size p) and every signal sized.
  ControllerState make_state(const VecP& theta_hat0) const;

  /// Phase 1 of a step: X, v, a, s and the output r = J s (eq. 6/20, 7) from the arm state and
  /// the desired trajectory at t_k. Must run before neighbours need r.
  StepStatus compute_output(const ArmState& arm, const TrajectorySample& desired,
                            ControllerState& state) const;

  /// Phase 2: u = Y Theta_hat - K_t s - J^T K_J X~ + J^T tau (eq. 8), tau of size m.
  void compute_torque(const VecX& tau, ControllerState& state) const;

  /// Adaptive law (eq. 9), Theta_hat' = -Gamma^-1 Y^T s, by one explicit Euler step of dt [s].
  void update_parameters(double dt, ControllerState& state) const;

 private:
  const ArmModel& model_;
  const Regressor& regressor_;
  ControllerGains gains_;
};

}  // namespace tasksync
