#pragma once
// A simulated arm: constant model + mutable state, advanced by classical RK4 (Boost.Odeint).

// odeint's Eigen support must follow odeint itself.
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "tasksync/plant/arm_model.hpp"
#include "tasksync/plant/arm_state.hpp"

namespace tasksync {

/// Joint friction tau_f = b qdot + f_c tanh(qdot / coulomb_velocity): viscous plus a Coulomb term
/// smoothed over coulomb_velocity so that the ODE stays Lipschitz for RK4. Empty vectors: none.
struct JointFriction {
  VecQ viscous;  ///< b_j [N m s/rad]
  VecQ coulomb;  ///< f_c,j [N m]
  double coulomb_velocity = 1e-3;  ///< [rad/s]
  bool empty() const { return viscous.size() == 0 && coulomb.size() == 0; }
  VecQ torque(const VecQ& qdot) const;
};

/// Integrates M q'' + C q' + g + tau_f(q') = u with the torque u held constant over each control
/// step (zero-order hold), split into `substeps` RK4 steps.
class ArmPlant {
 public:
  /// Odeint state: (q, qdot) stacked, size 2n.
  using OdeState = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxDof, 1>;

  /// @param model must outlive the plant. @throws std::invalid_argument if substeps < 1 or the
  ///        friction vectors are neither empty nor of size n.
  ArmPlant(const ArmModel& model, int substeps = 1, JointFriction friction = {});

  const ArmModel& model() const { return model_; }
  int substeps() const { return substeps_; }

  /// Advances `state` by dt [s] under torque u [N m] (size n). No allocation.
  void advance(ArmState& state, const VecQ& u, double dt);

 private:
  using Stepper = boost::numeric::odeint::runge_kutta4<OdeState, double, OdeState, double,
                                                       boost::numeric::odeint::vector_space_algebra>;
  const ArmModel& model_;
  int substeps_;
  JointFriction friction_;
  Stepper stepper_;
  OdeState x_;
};

}  // namespace tasksync
