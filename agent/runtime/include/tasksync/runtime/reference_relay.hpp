#pragma once
// A follower's share of the operator's reference (`operator.followers.share`, docs/operator.md):
// the paper's laws couple only the r_i (eq. 17, 25), so a follower that tracks its own nominal Xd
// is pulled little by an operator-moved leader. Every agent therefore also tells its
// out-neighbours the newest reference of the leader it knows, [o; h; tau] (VecRef), through the
// same delayed links as r_j: the leader sends its own (o = Xd_L - Xd at tau = t), a follower
// relays the newest (largest tau) its in-neighbours gave it. A follower's offset now is
//   o_i(t) = o(tau) + h(tau) (Xd(tau) - Xd(t)),
// so that an anchored offset (h = 1, the operator holding the leader at a point) means that point
// in the task frame and a relative one (h = 0) the same offset from the nominal path, whatever
// the delay. Xd_i = Xd + o_i, with o_i, o_i', o_i'' (eq. 6's v and a) from a critically damped
// filter of [o_i + h Xd; h].

#include <span>

#include "tasksync/control/trajectory.hpp"
#include "tasksync/runtime/incoming_link.hpp"
#include "tasksync/runtime/operator_input.hpp"

namespace tasksync {

/// What one incoming link gave at a control step.
struct NeighbourReference {
  VecRef reference;  ///< the sender's [o; h; tau] at the time read
  double weight;     ///< the edge's weight (LinkHealth), [0, 1]; 0: not heard
};

/// The leader's reference at `t`: its offset from the nominal Xd, anchored while `holding`.
VecRef leader_reference(const VecX& offset, bool holding, double t);

class ReferenceRelay {
 public:
  /// The spec and the trajectory must outlive the relay. Starts at the leader's reference of
  /// t = 0: o = 0, h = 0 (the nominal Xd), tau = 0 (finite: it crosses the wire).
  ReferenceRelay(const FollowerSharing& spec, const SinusoidTrajectory& trajectory, double dt);

  /// Xd_i, Xd_i', Xd_i'' at t from the nominal sample there: the filter's state, then the filter
  /// one step (semi-implicit Euler) towards the newest reference known. Steps in order, once each.
  TrajectorySample desired(const TrajectorySample& nominal);
  /// What this follower tells its out-neighbours: the newest reference of the leader it knows.
  const VecRef& shared() const { return newest_; }
  /// Takes the newest of what the in-neighbours' links gave (heard, weight > 0) and its own.
  void update(std::span<const NeighbourReference> heard);

 private:
  const FollowerSharing& spec_;
  const SinusoidTrajectory& trajectory_;
  double dt_;
  int m_;
  VecRef newest_;           ///< [o; h; tau]
  VecRef filtered_, rate_;  ///< the filter of [o_i + h Xd; h] and its rate
};

}  // namespace tasksync
