#include "tasksync/runtime/operator_input.hpp"

#include <cmath>
#include <cstdio>

namespace tasksync {
namespace {

/// Below this the returning Xd is the nominal one again [m, m/s]: (1 + x) e^-x, x = t/release,
/// gets there in about 24 release time constants from a 1 m offset, and the snap moves Xd by less.
constexpr double kEngagedTolerance = 1e-9;

void append_double(std::string& out, double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, ",%.17g", v);
  out += buf;
}

}  // namespace

std::string operator_csv_row(long step, double t, const OperatorReceipt& r) {
  std::string row = std::to_string(step);
  append_double(row, t);
  row += "," + std::to_string(r.seq) + (r.active ? ",1" : ",0");
  for (int a = 0; a < r.target.size(); ++a) append_double(row, r.target[a]);
  for (int a = 0; a < r.applied_target.size(); ++a) append_double(row, r.applied_target[a]);
  row += r.clamped ? ",1" : ",0";
  row += r.rate_limited ? ",1" : ",0";
  append_double(row, r.send_time);
  row += "," + std::to_string(r.wall_send_ns) + "," + std::to_string(r.wall_applied_ns) + "\n";
  return row;
}

OperatorInput::OperatorInput(const OperatorSpec& spec, double dt)
    : spec_(spec), dt_(dt), link_(spec.link), replaying_(!spec.trace.empty()) {
  spec_.check(dt);
}

void OperatorInput::file(const OperatorCommand& command) {
  if (replaying_) return;
  ++counts_.received;
  const netem::Arrival arrival = link_.fate(command.seq, command.send_time);
  if (arrival.lost) {
    ++counts_.lost;
    return;
  }
  for (int copy = 0; copy < arrival.copies; ++copy) {
    auto at = pending_.end();
    while (at != pending_.begin() && std::prev(at)->due > arrival.due) --at;
    pending_.insert(at, {arrival.due, command});
  }
}

bool OperatorInput::take_due(long k, OperatorReceipt& receipt) {
  const double t = k * dt_;
  bool any = false;
  const auto take = [&](const OperatorCommand& c) {
    // The newest command wins; what it replaces in the same step is a flood.
    if (any) {
      ++counts_.flood;
      if (c.seq < receipt.seq) return;
    }
    any = true;
    receipt.seq = c.seq;
    receipt.active = c.active;
    receipt.send_time = c.send_time;
    receipt.wall_send_ns = c.wall_send_ns;
    receipt.target = c.target;
  };
  if (replaying_) {
    for (; trace_next_ < spec_.trace_rows.size() && spec_.trace_rows[trace_next_].step <= k; ++trace_next_) {
      ++counts_.received;
      take(spec_.trace_rows[trace_next_].command);
    }
  } else {
    // A little slack: a due time computed as t_k must not wait for t_{k+1} over rounding.
    while (!pending_.empty() && pending_.front().due <= t + 1e-9 * dt_) {
      take(pending_.front().command);
      pending_.pop_front();
    }
  }
  if (!any) return false;
  if (receipt.active && !receipt.target.allFinite()) {
    ++counts_.nonfinite;
    return false;
  }
  if (spec_.rate > 0.0 && last_applied_step_ >= 0 && (k - last_applied_step_) * dt_ < 1.0 / spec_.rate - 1e-9 * dt_) {
    ++counts_.flood;
    return false;
  }
  return true;
}

void OperatorInput::apply(long k, const TrajectorySample& nominal, OperatorReceipt& receipt) {
  receipt.applied = true;
  ++counts_.applied;
  receipt.applied_target = receipt.target;
  last_applied_step_ = k;
  if (!receipt.active) {
    receipt.applied_target.setConstant(std::nan(""));
    if (active_) {
      offset_ = x_ - nominal.x;
      offset_dot_ = xdot_ - nominal.xdot;
    }
    active_ = false;
    return;
  }
  const VecX clamped = receipt.target.cwiseMax(spec_.workspace_min).cwiseMin(spec_.workspace_max);
  receipt.clamped = clamped != receipt.target;
  receipt.applied_target = clamped;
  counts_.clamped += receipt.clamped;
  // Faster than the limit: against the previous target while held, against Xd when taking hold.
  const VecX& from = active_ ? target_ : x_;
  const double elapsed = active_ ? (k - previous_applied_step_) * dt_ : dt_;
  receipt.rate_limited = (clamped - from).norm() > spec_.speed * elapsed;
  counts_.rate_limited += receipt.rate_limited;
  if (!active_) point_ = x_;  // taking hold: start from where Xd is (force mode: the nominal Xd)
  target_ = clamped;
  active_ = true;
  engaged_ = true;
}

TrajectorySample OperatorInput::desired(long k, const TrajectorySample& nominal, OperatorReceipt& receipt) {
  receipt.applied = false;
  receipt.wall_applied_ns = 0;
  receipt.clamped = receipt.rate_limited = false;
  if (!engaged_) {
    x_ = nominal.x;
    xdot_ = nominal.xdot;
  } else if (!active_) {
    x_ = nominal.x + offset_;
    xdot_ = nominal.xdot + offset_dot_;
  }
  previous_applied_step_ = last_applied_step_;
  if (take_due(k, receipt)) apply(k, nominal, receipt);
  if (spec_.mode == OperatorMode::kForce) {
    // Xd stays nominal: the force is a disturbance the leader's controller rejects (eq. 14).
    engaged_ = false;
    if (active_) step_point();
    return nominal;
  }
  if (!engaged_) return nominal;

  if (!active_) {
    // Let go: the offset from the nominal Xd decays critically damped (poles at -1/release), so
    // Xd and Xd' stay continuous and return to the nominal ones. Integrated as an offset, so
    // that it decays to zero whatever the nominal path does.
    if (offset_.norm() < kEngagedTolerance && offset_dot_.norm() < kEngagedTolerance) {
      engaged_ = false;
      return nominal;
    }
    const double w = 1.0 / spec_.release;
    const VecX offset_ddot = -w * w * offset_ - 2.0 * w * offset_dot_;
    const TrajectorySample out{x_, xdot_, nominal.xddot + offset_ddot};
    offset_dot_ += offset_ddot * dt_;  // semi-implicit Euler to t_{k+1}
    offset_ += offset_dot_ * dt_;
    return out;
  }
  // The held target, approached at no more than `speed`; then a critically damped filter (poles
  // at -1/smoothing). Its impulse response is positive with unit area, so |Xd'| stays within the
  // rate-limited point's speed once Xd' is.
  step_point();
  const double w = 1.0 / spec_.smoothing;
  const VecX xddot = w * w * (point_ - x_) - 2.0 * w * xdot_;
  const TrajectorySample out{x_, xdot_, xddot};
  xdot_ += xddot * dt_;  // semi-implicit Euler to t_{k+1}
  x_ += xdot_ * dt_;
  return out;
}

void OperatorInput::step_point() {
  const VecX step = target_ - point_;
  const double reach = spec_.speed * dt_;
  const VecX increment = step.norm() > reach ? VecX((reach / step.norm()) * step) : step;
  point_ += increment;
  point_dot_ = increment / dt_;
}

VecX OperatorInput::force(const VecX& x, const VecX& xdot) const {
  if (spec_.mode != OperatorMode::kForce || !active_) return VecX::Zero(x.size());
  // A spring-damper between the pointer and the end effector (a virtual coupling): damping on the
  // relative rate, so that a pointer moving with the arm does not drag it.
  const OperatorForce& f = spec_.force;
  VecX out = f.stiffness * (point_ - x) + f.damping * (point_dot_ - xdot);
  const double norm = out.norm();
  if (norm > f.max) out *= f.max / norm;
  return out;
}

}  // namespace tasksync
