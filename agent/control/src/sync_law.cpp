#include "tasksync/control/sync_law.hpp"

namespace tasksync {

VecX sync_torque(SyncLaw law, double ks, const VecX& r_i, std::span<const NeighbourOutput> neighbours) {
  VecX tau = VecX::Zero(r_i.size());
  for (const NeighbourOutput& nb : neighbours) {
    if (nb.weight <= 0.0) continue;
    switch (law) {
      case SyncLaw::kNone:
        break;
      case SyncLaw::kOutput:  // eq. (17)
        tau += nb.weight * ks * (nb.r - r_i);
        break;
      case SyncLaw::kDelayCompensated:  // eq. (25)
        tau += nb.weight * ks * (nb.d_squared * nb.r - (0.5 * nb.d_squared + 0.5) * r_i);
        break;
    }
  }
  return tau;
}

}  // namespace tasksync
