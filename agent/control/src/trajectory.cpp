#include "tasksync/control/trajectory.hpp"

#include <cmath>

namespace tasksync {

TrajectorySample SinusoidTrajectory::at(double t) const {
  const int m = dim();
  TrajectorySample sample{VecX(m), VecX(m), VecX(m)};
  for (int k = 0; k < m; ++k) {
    const double angle = omega[k] * t + phase[k];
    sample.x[k] = offset[k] + amplitude[k] * std::sin(angle);
    sample.xdot[k] = amplitude[k] * omega[k] * std::cos(angle);
    sample.xddot[k] = -amplitude[k] * omega[k] * omega[k] * std::sin(angle);
  }
  return sample;
}

}  // namespace tasksync
