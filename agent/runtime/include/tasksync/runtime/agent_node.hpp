#pragma once
// One agent as the network sees it: its AgentCore plus one IncomingLink per in-neighbour (the
// receive side: the delay operator's data, health and statistics of that link).
// The same node runs inside `tasksync sim` (samples handed over in memory) and inside each
// `tasksync agent` process (samples from DDS), so both compute the same numbers.

#include <optional>
#include <span>
#include <vector>

#include "tasksync/runtime/agent_core.hpp"
#include "tasksync/runtime/incoming_link.hpp"
#include "tasksync/runtime/reference_relay.hpp"
#include "tasksync/runtime/step_bounds.hpp"
#include "tasksync/runtime/step_telemetry.hpp"

namespace tasksync {

class AgentNode {
 public:
  /// @param index the agent's position in scenario.agents. The scenario must outlive the node.
  /// @param pacing how the agents' steps are paced, which sizes each link's history (StepBounds)
  /// @param joining the agent (re)starts into a running group: its neighbours are readmitted
  /// like a returning neighbour (LinkHealth).
  AgentNode(const Scenario& scenario, int index, Pacing pacing, bool joining = false);

  int index() const { return index_; }
  /// How far ahead of this agent each neighbour may be, and what its links hold.
  const StepBounds& bounds() const { return bounds_; }
  int id() const { return core_.id(); }
  const AgentCore& core() const { return core_; }
  /// The incoming links, in scenario order (CommunicationGraph::incoming): "slot" is an index
  /// into this, as in StepTelemetry's per-link vectors.
  const std::vector<IncomingLink>& links() const { return links_; }
  /// The receive gate (wire::OutputValidator) counts drops and latencies, and the agent process
  /// DDS's view of each sender, on the link itself.
  IncomingLink& link(int slot) { return links_[slot]; }
  /// The slot of the link from agent `sender_id`; -1 when it is no in-neighbour.
  int slot_of(int sender_id) const;
  /// A joining node enters the graph once on its path (FailurePolicy::rejoin_tracking_error);
  /// any other node is in it from the start.
  bool in_graph() const { return in_graph_; }

  /// The operator's leader only (Scenario::operator_spec): a command from the coordinator, which
  /// reaches Xd through the operator's link model.
  bool has_operator() const { return operator_.has_value(); }
  void file_operator(const OperatorCommand& command) { operator_->file(command); }
  /// The operator's command applied at the step begun last (applied == false: none).
  const OperatorReceipt& operator_receipt() const { return operator_receipt_; }
  /// Force mode: the operator's force on the end effector over the step begun last [N] (empty
  /// otherwise).
  const VecX& operator_force() const { return operator_force_; }
  /// Real-time clock: when that command was applied [ns, CLOCK_REALTIME], for its latency.
  void stamp_operator_applied(std::int64_t wall_ns) {
    if (operator_receipt_.applied) operator_receipt_.wall_applied_ns = wall_ns;
  }

  /// Phase 1 of step k: the output sample to publish. status != kOk ends the run.
  StepStatus begin_step(long k, OutputSample& out);
  /// The step begun last; -1 before the first.
  long step() const { return step_; }
  /// Files a neighbour's sample on incoming link `slot` (IncomingLink::receive: newer than the
  /// link's newest).
  void receive(int slot, const OutputSample& sample) { links_[slot].receive(sample); }
  /// In process (`sim`): files each in-neighbour's sample of this step from `outputs`, every
  /// agent's output in scenario order.
  void receive_all(std::span<const OutputSample> outputs);
  /// True once every incoming link holds the samples needed to evaluate r_j(t_k - T_ji(t_k)):
  /// the virtual clock's rule for when step k may be computed.
  bool has_inputs_for(long k) const;
  /// True once every incoming link has delivered its sender's step k (or later).
  bool has_received_through(long k) const;
  /// Phase 2 of step k: tau from the neighbours, u, telemetry; then advance to t_{k+1} unless
  /// `last`. Requires has_inputs_for(k) under the virtual clock.
  void finish_step(long k, bool last, StepTelemetry& out);

 private:
  const Scenario& scenario_;
  int index_;
  StepBounds bounds_;
  AgentCore core_;
  std::vector<IncomingLink> links_;
  std::vector<NeighbourOutput> inputs_;  ///< per incoming link: what tau_i reads
  std::vector<NeighbourReference> references_;  ///< per incoming link: the shared reference read
  TrajectorySample desired_;  ///< Xd at the step begun last
  std::optional<OperatorInput> operator_;  ///< the leader's operator input
  std::optional<ReferenceRelay> relay_;  ///< a follower's share of it (operator.followers)
  OperatorReceipt operator_receipt_;
  VecX operator_force_;
  bool in_graph_;             ///< false while a joining node is still off its path
  long step_ = -1;
};

}  // namespace tasksync
