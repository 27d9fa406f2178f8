#include "tasksync/runtime/agent_node.hpp"

#include <cmath>

namespace tasksync {

std::size_t history_capacity(const Scenario& s) {
  double total_delay = 0.0;
  for (const LinkSpec& l : s.links) total_delay += l.delay.upper_bound();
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
    histories_.emplace_back(capacity);
    newest_step_.push_back(-1);
    reports_.emplace_back();
    reports_.back().link = static_cast<int>(l);
    inputs_.push_back({VecX::Zero(m), link.d * link.d});
  }
}

StepStatus AgentNode::begin_step(long k, OutputSample& out) {
  const double t = k * scenario_.dt;
  const StepStatus status = core_.compute_output(scenario_.trajectory.at(t));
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
    ++counts.received;
    histories_[slot].push(sample.send_time, sample.r);
    newest_step_[slot] = sample.step;
    return true;
  }
  return false;
}

long AgentNode::needed_step(int slot, long k) const {
  const LinkSpec& link = scenario_.links[incoming_[slot]];
  const double t = k * scenario_.dt;
  const double send_time = t - link.delay.at(t);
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
  LinkResult result{report.counts, report.delay.quantile(0.5), report.delay.quantile(0.99),
                    report.delay.max()};
  result.counts.sent = sent;
  result.counts.lost = std::max(0L, sent - result.counts.received);
  return result;
}

bool AgentNode::has_received_through(long k) const {
  for (long newest : newest_step_) {
    if (newest < k) return false;
  }
  return true;
}

void AgentNode::finish_step(long k, bool last, StepTelemetry& out) {
  const double t = k * scenario_.dt;
  for (std::size_t slot = 0; slot < incoming_.size(); ++slot) {
    const LinkSpec& link = scenario_.links[incoming_[slot]];
    // Under the real-time clock nothing may have arrived yet: the link then contributes nothing.
    inputs_[slot].present = !histories_[slot].empty();
    if (!inputs_[slot].present) continue;
    const double send_time = t - link.delay.at(t);
    inputs_[slot].r = histories_[slot].at(send_time);  // r_j(0) before t = 0
    // The age of what was read: under the real-time clock the wanted sample may not have
    // arrived yet, and the newest one stands in for it.
    const double newest = histories_[slot].time(histories_[slot].size() - 1);
    reports_[slot].delay.add(t - std::max(std::min(send_time, newest), 0.0));
  }
  core_.compute_torque(scenario_.law, scenario_.ks, inputs_);

  const ControllerState& st = core_.state();
  out.agent = core_.id();
  out.step = k;
  out.t = t;
  out.status = StepStatus::kOk;
  out.x = st.x;
  out.xd = scenario_.trajectory.at(t).x;
  out.r = st.r;
  out.tau = st.tau;
  out.q = core_.arm().q;
  out.jt_tau = st.jt_tau;
  out.theta_hat = st.theta_hat;
  out.det_jjt = st.det_jjt;
  if (!last) core_.advance(scenario_.dt);
}

}  // namespace tasksync
