#include "tasksync/runtime/incoming_link.hpp"

#include <algorithm>
#include <span>

namespace tasksync {
namespace {

/// LinkHealth's log over the run, as LinkResult keeps it.
LinkResult::Health summarize(const LinkHealth& health) {
  LinkResult::Health out;
  out.deadline_missed = health.count(LinkEvent::Kind::kDeadlineMissed);
  out.recovered = health.count(LinkEvent::Kind::kRecovered);
  out.dropped = health.count(LinkEvent::Kind::kDropped);
  out.readmitted = health.count(LinkEvent::Kind::kReadmitted);
  out.dropped_seconds = health.dropped_seconds();
  out.events.assign(health.events().begin(), health.events().begin() + static_cast<long>(health.event_count()));
  out.events_total = static_cast<long>(health.event_total());
  return out;
}

bool sends_back(const Scenario& s, const LinkSpec& link) {
  return std::any_of(s.links.begin(), s.links.end(),
                     [&](const LinkSpec& back) { return back.from == link.to && back.to == link.from; });
}
}  // namespace

IncomingLink::IncomingLink(const Scenario& s, int link, std::size_t capacity, bool joining)
    : spec_(s.links[link]),
      policy_(s.failure),
      link_(link),
      sender_id_(s.agents[spec_.from].id),
      receiver_id_(s.agents[spec_.to].id),
      sends_back_(sends_back(s, spec_)),
      hears_us_(2 * capacity, true),
      health_(s.failure, s.dt, joining),
      value_{VecX::Zero(s.trajectory.dim()),
             s.operator_spec.shares_reference() ? VecRef::Zero(s.trajectory.dim() + 2) : VecRef()} {
  if (spec_.buffer) {
    buffered_.emplace(Buffered{netem::LinkModel(spec_.model), netem::Shim<LinkValue>(2 * capacity),
                               netem::JitterBuffer<LinkValue>(*spec_.buffer, capacity)});
  } else {
    history_.emplace(capacity);
  }
}

void IncomingLink::receive(const OutputSample& sample) {
  newest_step_ = sample.step;
  newest_send_time_ = sample.send_time;
  // Whether the sender hears us travels with the sample: it counts once the sample is used.
  const auto hears = std::span(sample.hears).first(static_cast<std::size_t>(sample.hears_count));
  hears_us_[static_cast<std::size_t>(sample.step) % hears_us_.size()] =
      !sends_back_ || std::find(hears.begin(), hears.end(), receiver_id_) != hears.end();
  if (buffered_) {
    // The link model decides the sample's fate; the shim holds it until it is due.
    const netem::Arrival arrival = buffered_->model.fate(sample.step, sample.send_time);
    if (arrival.lost) return;
    ++result_.received;
    for (int copy = 0; copy < arrival.copies; ++copy) {
      if (!buffered_->shim.hold(sample.step, sample.send_time, arrival.due, {sample.r, sample.reference})) {
        ++result_.late_dropped;
      }
    }
  } else {
    ++result_.received;
    history_->push(sample.send_time, {sample.r, sample.reference});
  }
}

long IncomingLink::needed_step(long k, double dt) const {
  const double t = k * dt;
  // Ideal: interpolation at t - T(t). Buffered: every sample that may be due by t.
  const double send_time = buffered_ ? t - spec_.model.min_delay() : t - spec_.delay().at(t);
  if (send_time <= 0.0) return 0;  // r_j(0) before t = 0
  // The first sample at or after send_time; at a sample boundary, wait for the next one too, so
  // that rounding can never make interpolation read a sample that has not arrived.
  return std::min(k, static_cast<long>(std::ceil(send_time / dt + 1e-9)));
}

LinkRead IncomingLink::read(double t, double dt, bool in_graph, VecX& r, VecRef& reference) {
  double staleness = 0.0;
  // T(t) once per step: the delay operator reads at t - T(t), and r_j(0) stands in while t < T(t).
  const double delay = buffered_ ? 0.0 : spec_.delay().at(t);
  const double effective =
      buffered_ ? read_buffered(t, value_, staleness) : read_ideal(t, t - delay, dt, value_, staleness);
  // What a read last wrote, as before a sample whose read failed (a gap) or before any sample.
  r = value_.r;
  reference = value_.reference;
  const double weight = health_.update(t, staleness, alive_ && in_graph, heard_);
  if (std::isnan(effective)) return {effective, 0.0};
  effective_.add(effective);
  // dT^/dt from the first sample that is not the start-up stand-in r_j(0).
  if (buffered_ || t >= delay) rate_.add(t, effective);
  return {effective, weight};
}

double IncomingLink::read_ideal(double t, double send_time, double dt, LinkValue& value, double& staleness) {
  // Under the real-time clock nothing may have arrived yet: the link then contributes nothing.
  staleness = std::nan("");
  if (history_->empty()) return std::nan("");
  double stands_for = 0.0;
  value = history_->at(send_time, policy_.deadline, &stands_for);  // r_j(0) before t = 0
  // Under the real-time clock the wanted sample may not have arrived yet (or never will): the
  // newest one, or the one before a gap, stands in for it. Before t = 0 r_j(0) is the paper's
  // own convention; later, a stand-in from after the wanted time (a neighbour that rejoined, of
  // which nothing that old exists) is just as far off.
  staleness = send_time <= 0.0 ? 0.0 : std::abs(send_time - stands_for);
  heard_ = hears_us_at(std::lround(std::floor(std::max(stands_for, 0.0) / dt + 1e-6)));
  // A stand-in sent after t (a sender ahead of this agent's clock) is used at age 0.
  const double effective = std::max(0.0, t - stands_for);
  delay_.add(effective);
  return effective;
}

double IncomingLink::read_buffered(double t, LinkValue& value, double& staleness) {
  Buffered& link = *buffered_;
  link.shim.release(t, [&](const netem::TimedSample<LinkValue>& s) {
    delay_.add(t - s.send_time);  // release - send
    link.last_release_time = t;
    if (s.step < link.last_released_step) ++result_.reordered;
    link.last_released_step = std::max(link.last_released_step, s.step);
    heard_ = hears_us_at(link.last_released_step);
    switch (link.buffer.push(s.step, s.send_time, s.value, t)) {
      case netem::JitterBuffer<LinkValue>::Push::kAccepted: break;
      case netem::JitterBuffer<LinkValue>::Push::kDuplicate: ++result_.duplicates; break;
      case netem::JitterBuffer<LinkValue>::Push::kLate: ++result_.late_dropped; break;
    }
  });
  staleness = t - link.last_release_time;
  double effective = 0.0;
  if (!link.buffer.read(t, value, effective)) {
    ++result_.gaps;
    return std::nan("");
  }
  return effective;
}

LinkResult IncomingLink::result() const {
  LinkResult out = result_;
  out.delay_p50 = delay_.quantile(0.5);
  out.delay_p99 = delay_.quantile(0.99);
  out.delay_max = delay_.max();
  out.latency_p50 = latency_.quantile(0.5);
  out.latency_p99 = latency_.quantile(0.99);
  out.latency_max = latency_.max();
  out.effective_p50 = effective_.quantile(0.5);
  out.effective_max = effective_.max();
  out.effective_rate_max = std::max(0.0, rate_.max());
  out.health = summarize(health_);
  return out;
}

}  // namespace tasksync
