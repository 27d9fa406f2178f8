#pragma once
// The receive side of one incoming link j -> i, in one place: the delay operator's data (the
// sender's sample history, or for an impaired or buffered link the shim and jitter buffer),
// what the newest sample was, whether the sender hears this agent, the link's failure handling
// (LinkHealth), and every statistic summary.json reports of it (LinkResult).
// Pure computation over control time: the transport, the validator and the clock stay outside.

#include <array>
#include <cmath>
#include <optional>
#include <vector>

#include "tasksync/control/sync_law.hpp"
#include "tasksync/netem/delay_statistics.hpp"
#include "tasksync/netem/jitter_buffer.hpp"
#include "tasksync/netem/link_model.hpp"
#include "tasksync/netem/sample_history.hpp"
#include "tasksync/netem/shim.hpp"
#include "tasksync/runtime/link_health.hpp"
#include "tasksync/runtime/link_result.hpp"
#include "tasksync/runtime/output_sample.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

/// What a link's history, shim and jitter buffer hold of each sample: r_j and the sender's shared
/// reference, delayed and interpolated alike (`a + (b - a) * w`, component by component).
struct LinkValue {
  VecX r;
  VecRef reference;
};
inline LinkValue operator+(const LinkValue& a, const LinkValue& b) { return {a.r + b.r, a.reference + b.reference}; }
inline LinkValue operator-(const LinkValue& a, const LinkValue& b) { return {a.r - b.r, a.reference - b.reference}; }
inline LinkValue operator*(const LinkValue& a, double w) { return {a.r * w, a.reference * w}; }

/// What one control step read from the link.
struct LinkRead {
  double effective_delay;  ///< T^, the age of what was read [s]; NaN: nothing playable (a gap)
  double weight;           ///< the edge's weight in tau_i, [0, 1]
};

class IncomingLink {
 public:
  /// @param link index into scenario.links; the scenario must outlive the link.
  /// @param capacity samples kept (StepBounds::history_capacity)
  /// @param joining the receiver (re)starts into a running group (LinkHealth)
  IncomingLink(const Scenario& scenario, int link, std::size_t capacity, bool joining);

  int link() const { return link_; }
  /// The sender's index in Scenario::agents, and its id.
  int sender_index() const { return spec_.from; }
  int sender() const { return sender_id_; }
  /// The newest sample filed; -1 / -inf before the first.
  long newest_step() const { return newest_step_; }
  double newest_send_time() const { return newest_send_time_; }

  /// Files a sample of the sender. Its step must be after newest_step() (the wire's validator
  /// guarantees it; in process samples come in order).
  void receive(const OutputSample& sample);
  /// A message on this link that input validation dropped.
  void reject(SampleReject reason) { result_.invalid.add(reason); }
  const RejectCounts<SampleReject>& rejected() const { return result_.invalid; }
  /// Publish-to-arrival latency of one accepted sample (agent processes only) [s].
  void add_latency(double seconds) { latency_.add(seconds); }
  /// DDS liveliness of the sender (real-time agent processes; always alive in process): evidence
  /// for LinkHealth at the next step.
  void set_sender_alive(bool alive) { alive_ = alive; }

  /// The sender's newest step that step k may depend on: what interpolation at t_k - T(t_k)
  /// reads, or, through a jitter buffer, every sample that the link model may make due by t_k.
  long needed_step(long k, double dt) const;

  /// The paper's delay operator at control time t: r_j(t - T(t)) into `r` (and the sender's
  /// reference of that time into `reference`), LinkHealth's step (`in_graph` false keeps a
  /// joining receiver's edges out), and the statistics.
  LinkRead read(double t, double dt, bool in_graph, VecX& r, VecRef& reference);

  const LinkHealth& health() const { return health_; }
  /// The account for summary.json; `sent` is left 0 for the caller who knows it.
  LinkResult result() const;

 private:
  /// Interpolation of the sender's history at `send_time` = t - T(t), holding across gaps
  /// longer than the failure deadline; returns T^ (NaN: nothing yet) and sets the data's staleness.
  double read_ideal(double t, double send_time, double dt, LinkValue& value, double& staleness);
  /// Shim and jitter buffer; returns T^, or NaN on a gap, and sets the time since the last
  /// release (NaN: nothing released yet).
  double read_buffered(double t, LinkValue& value, double& staleness);
  /// Whether the sender's output of `step` lists this agent among those it hears.
  bool hears_us_at(long step) const { return hears_us_[static_cast<std::size_t>(step) % hears_us_.size()]; }

  /// The shim and the jitter buffer of an impaired or buffered link.
  struct Buffered {
    netem::LinkModel model;
    netem::Shim<LinkValue> shim;
    netem::JitterBuffer<LinkValue> buffer;
    long last_released_step = -1;
    double last_release_time = std::nan("");  ///< control time of the newest release [s]
  };

  const LinkSpec& spec_;
  const FailurePolicy& policy_;
  int link_;
  int sender_id_;
  int receiver_id_;
  /// This agent sends to the sender too: the sender's word on whom it hears applies.
  bool sends_back_;
  std::optional<netem::SampleHistory<LinkValue>> history_;  ///< ideal links
  std::optional<Buffered> buffered_;                   ///< impaired or buffered links
  long newest_step_ = -1;
  double newest_send_time_ = -INFINITY;
  /// By step modulo its size: whether that output of the sender hears us.
  std::vector<bool> hears_us_;
  bool heard_ = true;  ///< the output in use hears us
  bool alive_ = true;  ///< DDS liveliness of the sender
  LinkHealth health_;
  netem::MaxRate rate_;               ///< dT^/dt
  netem::DelayStatistics delay_;      ///< release - send of every released sample
  netem::DelayStatistics effective_;  ///< T^ at every control step
  netem::DelayStatistics latency_;    ///< publish -> arrival
  LinkResult result_;                 ///< counts and rates kept as they happen
  LinkValue value_;                   ///< what the last read gave
};

}  // namespace tasksync
