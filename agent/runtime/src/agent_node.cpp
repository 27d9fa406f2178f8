#include "tasksync/runtime/agent_node.hpp"

#include <algorithm>
#include <cmath>
#include <span>
#include <stdexcept>

namespace tasksync {

std::size_t history_capacity(const Scenario& s) {
  double total_delay = 0.0;
  for (const LinkSpec& l : s.links) {
    total_delay += l.model.max_delay() + (l.buffer ? l.buffer->playout_delay : 0.0);
  }
  return static_cast<std::size_t>(std::ceil(total_delay / s.dt)) + 2 * s.agents.size() + 4;
}

LinkHealthSummary summarize(const LinkHealth& health) {
  LinkHealthSummary out;
  out.deadline_missed = health.count(LinkEvent::Kind::kDeadlineMissed);
  out.recovered = health.count(LinkEvent::Kind::kRecovered);
  out.dropped = health.count(LinkEvent::Kind::kDropped);
  out.readmitted = health.count(LinkEvent::Kind::kReadmitted);
  out.dropped_seconds = health.dropped_seconds();
  out.events.assign(health.events().begin(), health.events().begin() + static_cast<long>(health.event_count()));
  out.events_total = static_cast<long>(health.event_total());
  return out;
}

AgentNode::AgentNode(const Scenario& scenario, int index, bool joining)
    : scenario_(scenario), index_(index), core_(scenario.agents[index], scenario.substeps), in_graph_(!joining) {
  const std::size_t capacity = history_capacity(scenario);
  const int m = scenario.trajectory.dim();
  for (std::size_t l = 0; l < scenario.links.size(); ++l) {
    const LinkSpec& link = scenario.links[l];
    if (link.to != index) continue;
    incoming_.push_back(static_cast<int>(l));
    histories_.emplace_back(link.buffer ? 2 : capacity);
    buffered_.push_back(link.buffer ? std::make_unique<BufferedLink>(BufferedLink{
                                          netem::LinkModel(link.model), netem::Shim<VecX>(2 * capacity),
                                          netem::JitterBuffer<VecX>(*link.buffer, capacity), -1})
                                    : nullptr);
    newest_step_.push_back(-1);
    previous_effective_.push_back(std::nan(""));
    reports_.emplace_back();
    reports_.back().link = static_cast<int>(l);
    inputs_.push_back({VecX::Zero(m), link.d * link.d, 0.0});
    health_.emplace_back(scenario.failure, scenario.dt, joining);
    alive_.push_back(true);
    heard_.push_back(true);
    hears_us_.emplace_back(2 * capacity, true);
    bool sends_back = false;
    for (const LinkSpec& back : scenario.links) sends_back |= back.from == index && back.to == link.from;
    sends_back_.push_back(sends_back);
  }
  if (incoming_.size() > static_cast<std::size_t>(kMaxIncomingLinks)) {
    throw std::invalid_argument("agent " + std::to_string(id()) + ": more than " +
                                std::to_string(kMaxIncomingLinks) + " incoming links");
  }
}

StepStatus AgentNode::begin_step(long k, OutputSample& out) {
  const double t = k * scenario_.dt;
  step_ = k;
  desired_ = scenario_.trajectory.at(t);
  const StepStatus status = core_.compute_output(desired_);
  out.sender = core_.id();
  out.step = k;
  out.send_time = t;
  out.r = core_.state().r;
  out.x = core_.state().x;
  out.hears_count = 0;
  if (!in_graph_) in_graph_ = (core_.state().x - desired_.x).norm() < scenario_.failure.rejoin_tracking_error;
  // Off its path a joining node hears nobody, so that nobody readmits it yet.
  for (std::size_t slot = 0; slot < incoming_.size() && in_graph_; ++slot) {
    if (health_[slot].hears()) out.hears[out.hears_count++] = sender_id(static_cast<int>(slot));
  }
  return status;
}

bool AgentNode::receive(const OutputSample& sample) {
  for (std::size_t slot = 0; slot < incoming_.size(); ++slot) {
    if (sender_id(static_cast<int>(slot)) != sample.sender) continue;
    LinkCounts& counts = reports_[slot].counts;
    if (sample.step <= newest_step_[slot]) {
      // Already held: a duplicate, or a late sample that would go back in send time.
      ++(sample.step == newest_step_[slot] ? counts.duplicates : counts.late_dropped);
      return true;
    }
    newest_step_[slot] = sample.step;
    // Whether the sender hears us travels with the sample: it counts once the sample is used.
    const auto hears = std::span(sample.hears).first(static_cast<std::size_t>(sample.hears_count));
    hears_us_[slot][sample.step % hears_us_[slot].size()] =
        !sends_back_[slot] || std::find(hears.begin(), hears.end(), core_.id()) != hears.end();
    if (BufferedLink* link = buffered_[slot].get()) {
      // The link model decides the sample's fate; the shim holds it until it is due.
      const netem::Arrival arrival = link->model.fate(sample.step, sample.send_time);
      if (arrival.lost) return true;
      ++counts.received;
      for (int copy = 0; copy < arrival.copies; ++copy) {
        if (!link->shim.hold(sample.step, sample.send_time, arrival.due, sample.r)) ++counts.late_dropped;
      }
    } else {
      ++counts.received;
      histories_[slot].push(sample.send_time, sample.r);
    }
    return true;
  }
  return false;
}

long AgentNode::needed_step(int slot, long k) const {
  const LinkSpec& link = scenario_.links[incoming_[slot]];
  const double t = k * scenario_.dt;
  // Ideal: interpolation at t - T(t). Buffered: every sample that may be due by t.
  const double send_time = link.buffer ? t - link.model.min_delay() : t - link.delay().at(t);
  if (send_time <= 0.0) return 0;  // r_j(0) before t = 0
  // The first sample at or after send_time; at a sample boundary, wait for the next one too, so
  // that rounding can never make interpolation read a sample that has not arrived.
  return std::min(k, static_cast<long>(std::ceil(send_time / scenario_.dt + 1e-9)));
}

bool AgentNode::has_inputs_for(long k) const {
  for (std::size_t slot = 0; slot < incoming_.size(); ++slot) {
    if (newest_step_[slot] < needed_step(static_cast<int>(slot), k)) return false;
  }
  return true;
}

LinkResult AgentNode::link_result(int slot, long sent) const {
  const LinkReport& report = reports_[slot];
  LinkResult result;
  result.counts = report.counts;
  result.counts.sent = sent;
  result.counts.lost = std::max(0L, sent - result.counts.received);
  result.delay_p50 = report.delay.quantile(0.5);
  result.delay_p99 = report.delay.quantile(0.99);
  result.delay_max = report.delay.max();
  result.effective_p50 = report.effective.quantile(0.5);
  result.effective_max = report.effective.max();
  result.effective_rate_max = report.effective_rate_max;
  result.gaps = report.gaps;
  result.health = summarize(health_[slot]);
  return result;
}

bool AgentNode::has_received_through(long k) const {
  for (long newest : newest_step_) {
    if (newest < k) return false;
  }
  return true;
}

double AgentNode::read_ideal(int slot, double t, double& staleness) {
  netem::SampleHistory<VecX>& history = histories_[slot];
  // Under the real-time clock nothing may have arrived yet: the link then contributes nothing.
  staleness = std::nan("");
  if (history.empty()) return std::nan("");
  const double send_time = t - scenario_.links[incoming_[slot]].delay().at(t);
  double stands_for = 0.0;
  inputs_[slot].r = history.at(send_time, scenario_.failure.deadline, &stands_for);  // r_j(0) before t = 0
  // Under the real-time clock the wanted sample may not have arrived yet (or never will): the
  // newest one, or the one before a gap, stands in for it. Before t = 0 r_j(0) is the paper's
  // own convention; later, a stand-in from after the wanted time (a neighbour that rejoined, of
  // which nothing that old exists) is just as far off.
  staleness = send_time <= 0.0 ? 0.0 : std::abs(send_time - stands_for);
  const long used_step = std::lround(std::floor(std::max(stands_for, 0.0) / scenario_.dt + 1e-6));
  heard_[slot] = hears_us_[slot][used_step % hears_us_[slot].size()];
  // A stand-in sent after t (a sender ahead of this agent's clock) is used at age 0.
  const double effective = std::max(0.0, t - stands_for);
  reports_[slot].delay.add(effective);
  return effective;
}

double AgentNode::read_buffered(int slot, double t, double& staleness) {
  BufferedLink& link = *buffered_[slot];
  LinkReport& report = reports_[slot];
  link.shim.release(t, [&](const netem::TimedSample<VecX>& s) {
    report.delay.add(t - s.send_time);  // release - send
    link.last_release_time = t;
    if (s.step < link.last_released_step) ++report.counts.reordered;
    link.last_released_step = std::max(link.last_released_step, s.step);
    heard_[slot] = hears_us_[slot][link.last_released_step % hears_us_[slot].size()];
    switch (link.buffer.push(s.step, s.send_time, s.value, t)) {
      case netem::JitterBuffer<VecX>::Push::kAccepted: break;
      case netem::JitterBuffer<VecX>::Push::kDuplicate: ++report.counts.duplicates; break;
      case netem::JitterBuffer<VecX>::Push::kLate: ++report.counts.late_dropped; break;
    }
  });
  staleness = t - link.last_release_time;
  double effective = 0.0;
  if (!link.buffer.read(t, inputs_[slot].r, effective)) {
    ++report.gaps;
    return std::nan("");
  }
  return effective;
}

void AgentNode::finish_step(long k, bool last, StepTelemetry& out) {
  const double t = k * scenario_.dt;
  out.effective_delay.resize(static_cast<int>(incoming_.size()));
  out.link_weight.resize(static_cast<int>(incoming_.size()));
  for (std::size_t slot = 0; slot < incoming_.size(); ++slot) {
    const int s = static_cast<int>(slot);
    double staleness = 0.0;
    const double effective = buffered_[slot] ? read_buffered(s, t, staleness) : read_ideal(s, t, staleness);
    const double weight = health_[slot].update(t, staleness, alive_[slot] && in_graph_, heard_[slot]);
    inputs_[slot].weight = std::isnan(effective) ? 0.0 : weight;
    out.effective_delay[s] = effective;
    out.link_weight[s] = inputs_[slot].weight;
    if (std::isnan(effective)) continue;
    LinkReport& report = reports_[slot];
    report.effective.add(effective);
    // dT^/dt from the first sample that is not the start-up stand-in r_j(0).
    const bool startup = !buffered_[slot] && t < scenario_.links[incoming_[slot]].delay().at(t);
    if (startup) continue;
    if (!std::isnan(previous_effective_[slot])) {
      report.effective_rate_max =
          std::max(report.effective_rate_max, (effective - previous_effective_[slot]) / scenario_.dt);
    }
    previous_effective_[slot] = effective;
  }
  core_.compute_torque(scenario_.law, scenario_.ks, inputs_);

  const ControllerState& st = core_.state();
  out.agent = core_.id();
  out.step = k;
  out.t = t;
  out.status = StepStatus::kOk;
  out.x = st.x;
  out.xd = desired_.x;
  out.r = st.r;
  out.tau = st.tau;
  out.q = core_.arm().q;
  out.jt_tau = st.jt_tau;
  out.theta_hat = st.theta_hat;
  out.det_jjt = st.det_jjt;
  if (!last) core_.advance(scenario_.dt);
}

}  // namespace tasksync
