#include "tasksync/runtime/agent_node.hpp"

#include <algorithm>
#include <stdexcept>

namespace tasksync {

AgentNode::AgentNode(const Scenario& scenario, int index, Pacing pacing, bool joining)
    : scenario_(scenario),
      index_(index),
      bounds_(scenario, pacing, index),
      core_(scenario.agents[index], scenario.substeps),
      in_graph_(!joining) {
  const OperatorSpec& op = scenario.operator_spec;
  if (op.agent == index) {
    operator_.emplace(op, scenario.dt);
  } else if (op.shares_reference()) {
    relay_.emplace(op.followers, scenario.trajectory, scenario.dt);
  }
  const CommunicationGraph graph = scenario.graph();
  const std::vector<int>& incoming = graph.incoming(index);
  if (incoming.size() > static_cast<std::size_t>(kMaxIncomingLinks)) {
    throw std::invalid_argument("agent " + std::to_string(id()) + ": more than " +
                                std::to_string(kMaxIncomingLinks) + " incoming links");
  }
  links_.reserve(incoming.size());
  for (const int l : incoming) {
    links_.emplace_back(scenario, l, bounds_.history_capacity(scenario.links[l]), joining);
    inputs_.push_back({VecX::Zero(scenario.trajectory.dim()), scenario.links[l].d * scenario.links[l].d, 0.0});
    references_.push_back({VecRef(), 0.0});
  }
}

int AgentNode::slot_of(int sender_id) const {
  for (std::size_t slot = 0; slot < links_.size(); ++slot) {
    if (links_[slot].sender() == sender_id) return static_cast<int>(slot);
  }
  return -1;
}

StepStatus AgentNode::begin_step(long k, OutputSample& out) {
  const double t = k * scenario_.dt;
  step_ = k;
  const TrajectorySample nominal = scenario_.trajectory.at(t);
  desired_ = nominal;
  if (operator_) desired_ = operator_->desired(k, nominal, operator_receipt_);
  if (relay_) desired_ = relay_->desired(nominal);
  const StepStatus status = core_.compute_output(desired_);
  // Force mode: the operator's pull on the leader over [t_k, t_k+1], from X and X' = J q' at t_k.
  if (operator_ && scenario_.operator_spec.mode == OperatorMode::kForce) {
    operator_force_ = operator_->force(core_.state().x, core_.state().j * core_.arm().qdot);
    core_.push(operator_force_);
  }
  out.sender = core_.id();
  out.step = k;
  out.send_time = t;
  out.r = core_.state().r;
  out.x = core_.state().x;
  if (relay_) {
    out.reference = relay_->shared();
  } else if (scenario_.operator_spec.shares_reference()) {
    out.reference = leader_reference(desired_.x - nominal.x, operator_->holding(), t);  // the leader
  }
  out.hears_count = 0;
  if (!in_graph_) in_graph_ = (core_.state().x - desired_.x).norm() < scenario_.failure.rejoin_tracking_error;
  // Off its path a joining node hears nobody, so that nobody readmits it yet.
  for (std::size_t slot = 0; slot < links_.size() && in_graph_; ++slot) {
    if (links_[slot].health().hears()) out.hears[out.hears_count++] = links_[slot].sender();
  }
  return status;
}

void AgentNode::receive_all(std::span<const OutputSample> outputs) {
  for (IncomingLink& link : links_) link.receive(outputs[link.sender_index()]);
}

bool AgentNode::has_inputs_for(long k) const {
  return std::all_of(links_.begin(), links_.end(),
                     [&](const IncomingLink& l) { return l.newest_step() >= l.needed_step(k, scenario_.dt); });
}

bool AgentNode::has_received_through(long k) const {
  return std::all_of(links_.begin(), links_.end(), [&](const IncomingLink& l) { return l.newest_step() >= k; });
}

void AgentNode::finish_step(long k, bool last, StepTelemetry& out) {
  const double t = k * scenario_.dt;
  const int n = static_cast<int>(links_.size());
  out.effective_delay.resize(n);
  out.link_weight.resize(n);
  for (int slot = 0; slot < n; ++slot) {
    const LinkRead read = links_[slot].read(t, scenario_.dt, in_graph_, inputs_[slot].r, references_[slot].reference);
    inputs_[slot].weight = read.weight;
    references_[slot].weight = read.weight;
    out.effective_delay[slot] = read.effective_delay;
    out.link_weight[slot] = read.weight;
  }
  core_.compute_torque(scenario_.law, scenario_.ks, inputs_);
  if (relay_) relay_->update(references_);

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
  out.has_operator = operator_.has_value();
  if (operator_) {
    out.operator_receipt = operator_receipt_;
    out.operator_counts = operator_->counts();
  }
  if (!last) core_.advance(scenario_.dt);
}

}  // namespace tasksync
