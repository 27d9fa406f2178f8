#pragma once
// A simulated arm: constant model + mutable state, advanced by classical RK4 (Boost.Odeint).

// odeint's Eigen support must follow odeint itself.
#include <boost/numeric/odeint.hpp>
#include <boost/numeric/odeint/external/eigen/eigen.hpp>

#include "tasksync/plant/arm_model.hpp"

namespace tasksync {

/// Mutable joint state of one arm.
struct ArmState {
  VecQ q;     ///< joint angles [rad], size n
  VecQ qdot;  ///< joint rates [rad/s], size n
};

/// Integrates M q'' + C q' + g = u with the torque u held constant over each control step
/// (zero-order hold), split into `substeps` RK4 steps.
class ArmPlant {
 public:
  /// Odeint state: (q, qdot) stacked, size 2n.
  using OdeState = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * kMaxDof, 1>;

  /// @param model must outlive the plant. @throws std::invalid_argument if substeps < 1.
  ArmPlant(const ArmModel& model, int substeps = 1);

  const ArmModel& model() const { return model_; }
  int substeps() const { return substeps_; }

  /// Advances `state` by dt [s] under torque u [N m] (size n). No allocation.
  void advance(ArmState& state, const VecQ& u, double dt);

 private:
  using Stepper = boost::numeric::odeint::runge_kutta4<OdeState, double, OdeState, double,
                                                       boost::numeric::odeint::vector_space_algebra>;
  const ArmModel& model_;
  int substeps_;
  Stepper stepper_;
  OdeState x_;
};

}  // namespace tasksync
