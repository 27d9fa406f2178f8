#pragma once
// What an agent publishes every control step (the wire's AgentOutputMsg), in fixed-capacity
// members: the control step does not allocate.

#include <array>

#include "tasksync/plant/types.hpp"
#include "tasksync/scenario/scenario.hpp"  // kMaxIncomingLinks: also the most ids `hears` lists

namespace tasksync {

/// The leader's reference as one agent tells it (`operator.followers.share`, docs/operator.md):
/// [o (m): the leader's offset from the nominal Xd [m]; h: 1 while the offset is anchored in the
/// task frame (the operator holds the leader), 0 while it is relative to the nominal path; tau:
/// the leader's time of it [s]]. Empty when the scenario does not share it.
using VecRef = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxTaskDim + 2, 1>;

/// What an agent publishes every control step (the wire's AgentOutputMsg).
struct OutputSample {
  int sender = 0;          ///< agent id
  long step = 0;           ///< control step index k
  double send_time = 0.0;  ///< t_k = k dt [s]
  VecX r;                  ///< r_i(t_k), eq. 7
  VecX x;                  ///< X_i(t_k) [m], for the metrics
  VecRef reference;        ///< the shared reference (empty: not shared)
  /// Ids of the in-neighbours whose data reaches the sender fresh (LinkHealth::hears): a
  /// neighbour missing here drops its side of the edge too (docs/reliability.md).
  std::array<int, kMaxIncomingLinks> hears{};
  int hears_count = 0;
};

}  // namespace tasksync
