#include "tasksync/runtime/reference_relay.hpp"

namespace tasksync {

VecRef leader_reference(const VecX& offset, bool holding, double t) {
  VecRef out(offset.size() + 2);
  out << offset, holding ? 1.0 : 0.0, t;
  return out;
}

ReferenceRelay::ReferenceRelay(const FollowerSharing& spec, const SinusoidTrajectory& trajectory, double dt)
    : spec_(spec),
      trajectory_(trajectory),
      dt_(dt),
      m_(trajectory.dim()),
      newest_(leader_reference(VecX::Zero(m_), false, 0.0)),
      filtered_(VecRef::Zero(m_ + 1)),
      rate_(VecRef::Zero(m_ + 1)) {}

TrajectorySample ReferenceRelay::desired(const TrajectorySample& nominal) {
  const double h = newest_[m_], tau = newest_[m_ + 1];
  // The leader's offset of tau as an offset from the nominal Xd now: its anchored part stays
  // where it was in the task frame while the nominal path moved on over the delay.
  VecX offset = newest_.head(m_);
  if (h > 0.0) offset += h * (trajectory_.at(tau).x - nominal.x);
  // Filtered as u = o_i + h Xd (the anchored part in the task frame, still while the operator
  // holds a point) and h, both with poles at -1/smoothing (as the leader's own target filter),
  // then o_i = u - h Xd with its two derivatives by the product rule.
  VecRef input(m_ + 1);
  input.head(m_) = offset + h * nominal.x;
  input[m_] = h;
  const double w = 1.0 / spec_.smoothing;
  const VecRef accel = w * w * (input - filtered_) - 2.0 * w * rate_;
  const double fh = filtered_[m_], fhdot = rate_[m_], fhddot = accel[m_];
  const TrajectorySample out{
      nominal.x + filtered_.head(m_) - fh * nominal.x,
      nominal.xdot + rate_.head(m_) - fhdot * nominal.x - fh * nominal.xdot,
      nominal.xddot + accel.head(m_) - fhddot * nominal.x - 2.0 * fhdot * nominal.xdot - fh * nominal.xddot};
  rate_ += accel * dt_;  // semi-implicit Euler to the next step
  filtered_ += rate_ * dt_;
  return out;
}

void ReferenceRelay::update(std::span<const NeighbourReference> heard) {
  for (const NeighbourReference& n : heard) {
    if (n.weight > 0.0 && n.reference[m_ + 1] > newest_[m_ + 1]) newest_ = n.reference;
  }
}

}  // namespace tasksync
