#pragma once
// Desired task-space trajectory Xd(t), twice differentiable (paper Section III).

#include "tasksync/plant/types.hpp"

namespace tasksync {

/// Xd, Xd', Xd'' at one instant, each of size m.
struct TrajectorySample {
  VecX x;     ///< [m]
  VecX xdot;  ///< [m/s]
  VecX xddot; ///< [m/s^2]
};

/// Per axis k: Xd_k(t) = offset_k + amplitude_k sin(omega_k t + phase_k).
struct SinusoidTrajectory {
  VecX offset;     ///< [m]
  VecX amplitude;  ///< [m]
  VecX omega;      ///< [rad/s]
  VecX phase;      ///< [rad]

  int dim() const { return static_cast<int>(offset.size()); }
  TrajectorySample at(double t) const;
};

}  // namespace tasksync
