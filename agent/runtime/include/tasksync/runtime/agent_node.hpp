#pragma once
// One agent as the network sees it: its AgentCore plus the receive side of each incoming link
// (a bounded history of the neighbour's samples, read at t - T_ji(t)) and per-link statistics.
// The same node runs inside `tasksync sim` (samples handed over in memory) and inside each
// `tasksync agent` process (samples from DDS), so both compute the same numbers.

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "tasksync/netem/delay_statistics.hpp"
#include "tasksync/netem/jitter_buffer.hpp"
#include "tasksync/netem/link_model.hpp"
#include "tasksync/netem/sample_history.hpp"
#include "tasksync/netem/shim.hpp"
#include "tasksync/runtime/agent_core.hpp"
#include "tasksync/runtime/link_health.hpp"
#include "tasksync/runtime/run_metrics.hpp"

namespace tasksync {

/// Incoming links per agent.
inline constexpr int kMaxIncomingLinks = 16;

/// What an agent publishes every control step (the wire's AgentOutput).
struct OutputSample {
  int sender = 0;          ///< agent id
  long step = 0;           ///< control step index k
  double send_time = 0.0;  ///< t_k = k dt [s]
  VecX r;                  ///< r_i(t_k), eq. 7
  VecX x;                  ///< X_i(t_k) [m], for the metrics
  /// Ids of the in-neighbours whose data reaches the sender fresh (LinkHealth::hears): a
  /// neighbour missing here drops its side of the edge too (docs/reliability.md).
  std::array<int, kMaxIncomingLinks> hears{};
  int hears_count = 0;
};
/// One number per incoming link.
using VecLinks = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxIncomingLinks, 1>;

/// Everything the coordinator records of one agent at one control step.
struct StepTelemetry {
  int agent = 0;
  long step = 0;
  double t = 0.0;
  StepStatus status = StepStatus::kOk;
  VecX x, xd, r, tau;
  VecQ q, jt_tau;
  VecP theta_hat;
  double det_jjt = 0.0;
  VecLinks effective_delay;  ///< per incoming link: T^, the age of what tau used [s]; NaN: gap
  VecLinks link_weight;      ///< per incoming link: the edge's weight in tau (LinkHealth)
  /// False: a placeholder for a step the coordinator never got from this agent (it was down);
  /// only agent, step, t and xd are set.
  bool present = true;
};

/// Receive-side counters and measured delays of one incoming link.
struct LinkReport {
  int link = 0;  ///< index into Scenario::links
  LinkCounts counts;
  netem::DelayStatistics delay;      ///< release - send of every released sample
  netem::DelayStatistics effective;  ///< T^ at every control step
  long gaps = 0;                     ///< steps with nothing playable
  double effective_rate_max = 0.0;   ///< largest dT^/dt (eq. 22 asks < 1)
};

/// A link's failure handling over the run, as LinkHealth logged it.
LinkHealthSummary summarize(const LinkHealth& health);

class AgentNode {
 public:
  /// @param index the agent's position in scenario.agents. The scenario must outlive the node.
  /// @param joining the agent (re)starts into a running group: its neighbours are readmitted
  /// like a returning neighbour (LinkHealth).
  AgentNode(const Scenario& scenario, int index, bool joining = false);

  int index() const { return index_; }
  int id() const { return core_.id(); }
  const AgentCore& core() const { return core_; }
  /// Scenario link indices this agent receives on.
  const std::vector<int>& incoming_links() const { return incoming_; }
  /// Agent id of the sender on incoming link `slot`.
  int sender_id(int slot) const { return scenario_.agents[scenario_.links[incoming_[slot]].from].id; }
  const std::vector<LinkReport>& link_reports() const { return reports_; }
  const LinkHealth& link_health(int slot) const { return health_[slot]; }
  /// A joining node enters the graph once on its path (FailurePolicy::rejoin_tracking_error);
  /// any other node is in it from the start.
  bool in_graph() const { return in_graph_; }
  /// DDS liveliness of the sender on `slot` (always alive in memory); read at the next step.
  void set_sender_alive(int slot, bool alive) { alive_[slot] = alive; }
  /// The account of incoming link `slot` for summary.json; `sent` is the sender's count.
  LinkResult link_result(int slot, long sent) const;

  /// Phase 1 of step k: the output sample to publish. status != kOk ends the run.
  StepStatus begin_step(long k, OutputSample& out);
  /// The step begun last; -1 before the first.
  long step() const { return step_; }
  /// Files a neighbour's sample under its link; repeated or out-of-order steps are counted and
  /// dropped, samples from agents that are not neighbours are ignored (returns false).
  bool receive(const OutputSample& sample);
  /// True once every incoming link holds the samples needed to evaluate r_j(t_k - T_ji(t_k)):
  /// the virtual clock's rule for when step k may be computed.
  bool has_inputs_for(long k) const;
  /// True once every incoming link has delivered its sender's step k (or later).
  bool has_received_through(long k) const;
  /// Phase 2 of step k: tau from the neighbours, u, telemetry; then advance to t_{k+1} unless
  /// `last`. Requires has_inputs_for(k) under the virtual clock.
  void finish_step(long k, bool last, StepTelemetry& out);

 private:
  /// The sender's newest step that step k may depend on: what interpolation at t_k - T(t_k)
  /// reads, or, through a jitter buffer, every sample that the link model may make due by t_k.
  long needed_step(int slot, long k) const;
  /// The paper's delay operator: r_j(t - T(t)) by interpolation, holding across gaps longer
  /// than the failure deadline; returns T^ (NaN: nothing yet) and sets the data's staleness.
  double read_ideal(int slot, double t, double& staleness);
  /// Shim and jitter buffer; returns T^, or NaN on a gap, and sets the time since the last
  /// release (NaN: nothing released yet).
  double read_buffered(int slot, double t, double& staleness);

  /// The shim and the jitter buffer of one impaired or buffered link.
  struct BufferedLink {
    netem::LinkModel model;
    netem::Shim<VecX> shim;
    netem::JitterBuffer<VecX> buffer;
    long last_released_step = -1;
    double last_release_time = std::nan("");  ///< node time of the newest release [s]
  };

  const Scenario& scenario_;
  int index_;
  AgentCore core_;
  std::vector<int> incoming_;
  std::vector<netem::SampleHistory<VecX>> histories_;   ///< per incoming link (ideal links)
  std::vector<std::unique_ptr<BufferedLink>> buffered_;  ///< per incoming link, null if ideal
  std::vector<long> newest_step_;                       ///< per incoming link, -1 when none arrived
  std::vector<double> previous_effective_;              ///< T^ of the last step, for dT^/dt
  std::vector<LinkReport> reports_;
  std::vector<LinkHealth> health_;   ///< per incoming link
  std::vector<bool> alive_;          ///< per incoming link: DDS liveliness of the sender
  std::vector<bool> heard_;          ///< per incoming link: the output in use hears us
  /// Per incoming link, by step modulo its size: whether that output of the sender hears us.
  std::vector<std::vector<bool>> hears_us_;
  std::vector<bool> sends_back_;     ///< per incoming link: this agent sends to that sender too
  std::vector<NeighbourOutput> inputs_;
  TrajectorySample desired_;  ///< Xd at the step begun last
  bool in_graph_;             ///< false while a joining node is still off its path
  long step_ = -1;
};

/// Capacity of each link's sample history: enough for any agent's lead over another (bounded by
/// the delays along a path) plus the longest delay, so a needed sample is never overwritten.
std::size_t history_capacity(const Scenario& scenario);

}  // namespace tasksync
