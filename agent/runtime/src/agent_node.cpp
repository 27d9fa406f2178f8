#include "tasksync/runtime/agent_node.hpp"

#include <cmath>
#include <stdexcept>

namespace tasksync {

std::size_t history_capacity(const Scenario& s) {
  double total_delay = 0.0;
  for (const LinkSpec& l : s.links) {
    total_delay += l.model.max_delay() + (l.buffer ? l.buffer->playout_delay : 0.0);
  }
  return static_cast<std::size_t>(std::ceil(total_delay / s.dt)) + 2 * s.agents.size() + 4;
}

AgentNode::AgentNode(const Scenario& scenario, int index)
    : scenario_(scenario), index_(index), core_(scenario.agents[index], scenario.substeps) {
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
    inputs_.push_back({VecX::Zero(m), link.d * link.d});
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
  return result;
}

bool AgentNode::has_received_through(long k) const {
  for (long newest : newest_step_) {
    if (newest < k) return false;
  }
  return true;
}

double AgentNode::read_ideal(int slot, double t) {
  netem::SampleHistory<VecX>& history = histories_[slot];
  // Under the real-time clock nothing may have arrived yet: the link then contributes nothing.
  inputs_[slot].present = !history.empty();
  if (!inputs_[slot].present) return std::nan("");
  const double send_time = t - scenario_.links[incoming_[slot]].delay().at(t);
  inputs_[slot].r = history.at(send_time);  // r_j(0) before t = 0
  // The age of what was read: under the real-time clock the wanted sample may not have arrived
  // yet, and the newest one stands in for it.
  const double read_time = std::max(std::min(send_time, history.time(history.size() - 1)), 0.0);
  reports_[slot].delay.add(t - read_time);
  return t - read_time;
}

double AgentNode::read_buffered(int slot, double t) {
  BufferedLink& link = *buffered_[slot];
  LinkReport& report = reports_[slot];
  link.shim.release(t, [&](const netem::TimedSample<VecX>& s) {
    report.delay.add(t - s.send_time);  // release - send
    if (s.step < link.last_released_step) ++report.counts.reordered;
    link.last_released_step = std::max(link.last_released_step, s.step);
    switch (link.buffer.push(s.step, s.send_time, s.value, t)) {
      case netem::JitterBuffer<VecX>::Push::kAccepted: break;
      case netem::JitterBuffer<VecX>::Push::kDuplicate: ++report.counts.duplicates; break;
      case netem::JitterBuffer<VecX>::Push::kLate: ++report.counts.late_dropped; break;
    }
  });
  double effective = 0.0;
  inputs_[slot].present = link.buffer.read(t, inputs_[slot].r, effective);
  if (!inputs_[slot].present) {
    ++report.gaps;
    return std::nan("");
  }
  return effective;
}

void AgentNode::finish_step(long k, bool last, StepTelemetry& out) {
  const double t = k * scenario_.dt;
  out.effective_delay.resize(static_cast<int>(incoming_.size()));
  for (std::size_t slot = 0; slot < incoming_.size(); ++slot) {
    const int s = static_cast<int>(slot);
    const double effective = buffered_[slot] ? read_buffered(s, t) : read_ideal(s, t);
    out.effective_delay[s] = effective;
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
