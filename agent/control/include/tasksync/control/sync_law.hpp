#pragma once
// Synchronizing control tau_i from the neighbours' outputs r_j (paper eq. 17 and eq. 25).
// The law never knows how r_j arrived: delayed, interpolated or over which transport.

#include <span>

#include "tasksync/plant/types.hpp"

namespace tasksync {

enum class SyncLaw {
  kNone,              ///< tau = 0: independent tracking
  kOutput,            ///< eq. 17: tau_i = sum_j Ks (r_j - r_i)
  kDelayCompensated,  ///< eq. 25: tau_i = sum_j Ks (d_ji^2 r_j(t - T_ji) - (d_ji^2/2 + 1/2) r_i)
};

/// What agent i holds of one neighbour j at time t.
struct NeighbourOutput {
  VecX r;                ///< r_j(t - T_ji(t)) [m/s], size m
  double d_squared = 1;  ///< d_ji^2 of eq. 24 (used by eq. 25 only)
  /// The edge's share in [0, 1] (docs/reliability.md): 0 while nothing has arrived from j or
  /// while j is dropped, fading between; it scales the edge's whole term.
  double weight = 1.0;
};

/// tau_i [m/s * Ks units], size m. No allocation.
VecX sync_torque(SyncLaw law, double ks, const VecX& r_i, std::span<const NeighbourOutput> neighbours);

}  // namespace tasksync
