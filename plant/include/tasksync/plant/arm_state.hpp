#pragma once
// The mutable joint state of one arm, apart from the integrator that advances it: controllers
// read it without pulling in Boost.Odeint.

#include "tasksync/plant/types.hpp"

namespace tasksync {

/// Mutable joint state of one arm.
struct ArmState {
  VecQ q;     ///< joint angles [rad], size n
  VecQ qdot;  ///< joint rates [rad/s], size n
};

}  // namespace tasksync
