#include "tasksync/control/task_space_controller.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

namespace tasksync {
namespace {

template <typename Vec>
void check_gain(const Vec& gain, int expected, const char* name) {
  if (gain.size() != expected) {
    throw std::invalid_argument(std::string(name) + ": expected " + std::to_string(expected) +
                                " entries, got " + std::to_string(gain.size()));
  }
  if (!((gain.array() > 0.0).all() && gain.allFinite())) {
    throw std::invalid_argument(std::string(name) + ": every entry must be positive and finite");
  }
}

}  // namespace

TaskSpaceController::TaskSpaceController(const ArmModel& model, const Regressor& regressor,
                                         ControllerGains gains)
    : model_(model), regressor_(regressor), gains_(std::move(gains)) {
  if (regressor.dof() != model.dof()) throw std::invalid_argument("regressor and arm differ in joint count");
  check_gain(gains_.kt, model.dof(), "Kt");
  check_gain(gains_.lambda, model.task_dim(), "Lambda");
  check_gain(gains_.kj, model.task_dim(), "KJ");
  check_gain(gains_.gamma_inv, regressor.parameter_count(), "gamma_inv");
}

ControllerState TaskSpaceController::make_state(const VecP& theta_hat0) const {
  const int n = model_.dof(), m = model_.task_dim(), p = regressor_.parameter_count();
  if (theta_hat0.size() != p) {
    throw std::invalid_argument("theta_hat0: expected " + std::to_string(p) + " entries, got " +
                                std::to_string(theta_hat0.size()));
  }
  ControllerState s;
  s.theta_hat = theta_hat0;
  s.x = s.x_tilde = s.x_tilde_dot = s.r = s.tau = VecX::Zero(m);
  s.j = MatXQ::Zero(m, n);
  s.v = s.a = s.s = s.psi = s.subtask_error = s.jt_tau = s.u = VecQ::Zero(n);
  s.y = MatQP::Zero(n, p);
  return s;
}

StepStatus TaskSpaceController::compute_output(const ArmState& arm, const TrajectorySample& desired,
                                               ControllerState& state) const {
  const int n = model_.dof();
  assert(arm.q.size() == n && arm.qdot.size() == n && desired.x.size() == model_.task_dim());
  assert(state.theta_hat.size() == regressor_.parameter_count());  // made by make_state
  const auto lambda = gains_.lambda.asDiagonal();
  const VecQ& q = arm.q;
  const VecQ& qdot = arm.qdot;

  MatXQ j_dot;
  model_.task_kinematics(q, qdot, state.x, state.j, j_dot);
  const MatXQ& j = state.j;
  const VecX x_dot = j * qdot;
  state.x_tilde = state.x - desired.x;
  state.x_tilde_dot = x_dot - desired.xdot;

  // Reference task velocity and its derivative: e = Xd' - Lambda X~, e' = Xd'' - Lambda X~'.
  const VecX e = desired.xdot - lambda * state.x_tilde;
  const VecX e_dot = desired.xddot - lambda * state.x_tilde_dot;

  // eq. (20): J+ = J^T (J J^T)^-1; for n = m this is J^-1 and the projector vanishes (eq. 6).
  const MatXX jjt = j * j.transpose();
  MatXX jjt_inv;
  state.det_jjt = invert_task_matrix(jjt, jjt_inv);
  if (!(state.det_jjt > kMinDetJJt)) return std::isfinite(state.det_jjt) ? StepStatus::kSingular : StepStatus::kNonFinite;
  const MatQX j_pinv = j.transpose() * jjt_inv;
  // d/dt J+ = J'^T (JJ^T)^-1 - J^T (JJ^T)^-1 (J' J^T + J J'^T) (JJ^T)^-1
  const MatXX jjt_dot = j_dot * j.transpose() + j * j_dot.transpose();
  const MatQX j_pinv_dot = j_dot.transpose() * jjt_inv - j_pinv * jjt_dot * jjt_inv;
  // The null-space projector N = 1 - J+ J and its rate N' = -(J+' J + J+ J'), applied to
  // vectors through the m-dimensional task space instead of formed as n x n matrices.
  const auto project = [&](const VecQ& z) -> VecQ { return z - j_pinv * (j * z); };

  VecQ psi_dot(n);
  evaluate_subtasks(gains_.subtasks, model_, q, qdot, state.psi, psi_dot);

  // eq. (20): v, a = dv/dt exactly, s = qdot - v.
  state.v = j_pinv * e + project(state.psi);
  state.a = j_pinv * e_dot + j_pinv_dot * e - (j_pinv_dot * (j * state.psi) + j_pinv * (j_dot * state.psi)) +
            project(psi_dot);
  state.s = qdot - state.v;
  state.r = j * state.s;                                   // eq. (7): r = X~' + Lambda X~
  state.subtask_error = project(qdot - state.psi);         // eq. (21): e_N
  regressor_.compute(q, qdot, state.v, state.a, state.y);
  return state.r.allFinite() && state.y.allFinite() ? StepStatus::kOk : StepStatus::kNonFinite;
}

void TaskSpaceController::compute_torque(const VecX& tau, ControllerState& state) const {
  assert(tau.size() == model_.task_dim());
  state.tau = tau;
  state.jt_tau = state.j.transpose() * tau;
  // eq. (8)
  state.u = state.y * state.theta_hat - gains_.kt.asDiagonal() * state.s -
            state.j.transpose() * (gains_.kj.asDiagonal() * state.x_tilde) + state.jt_tau;
}

void TaskSpaceController::update_parameters(double dt, ControllerState& state) const {
  state.theta_hat -= dt * (gains_.gamma_inv.asDiagonal() * (state.y.transpose() * state.s));  // eq. (9)
}

}  // namespace tasksync
