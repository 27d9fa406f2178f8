#pragma once
// What an agent does when a neighbour falls silent (docs/reliability.md, scenario key `failure`).
// Per incoming link, once per control step, from three pieces of evidence: how stale the delay
// operator's data is (the shim's gap tracking), whether DDS still sees the sender alive
// (liveliness), and whether the sender still hears this agent (its outputs say whom it hears).
//
//   live --(stale > deadline)--> silent: the last value holds, the edge's weight fades 1 -> 0
//   silent --(fresh again)--> live: the weight comes back at the same rate
//   live/silent --(liveliness lost | stale > drop_after | the sender no longer hears us)--> dropped
//   dropped --(fresh and alive and heard, all for readmit_after)--> live, weight rising from 0
//
// The weight scales the edge's whole term of eq. 17 / eq. 25, so an edge dropped on both sides
// (each side on its own evidence, or told by the other) leaves a balanced graph balanced.
// Pure computation over explicit times: no clock, no transport.

#include <array>
#include <cstddef>

#include "tasksync/scenario/failure_policy.hpp"

namespace tasksync {

enum class LinkState {
  kWaiting,  ///< nothing arrived yet (run start): weight 0, not yet evidence of anything
  kLive,     ///< fresh data: the weight rises to 1
  kSilent,   ///< stale past the deadline: the last value holds, the weight fades to 0
  kDropped,  ///< the edge is out (weight 0) until the neighbour is readmitted
};

enum class DropCause { kNone, kLiveliness, kStale, kPeer };

struct LinkEvent {
  enum class Kind { kDeadlineMissed, kRecovered, kDropped, kReadmitted };
  Kind kind = Kind::kDeadlineMissed;
  double t = 0.0;                     ///< control time of the step that saw it [s]
  DropCause cause = DropCause::kNone;  ///< kDropped only
};

const char* to_string(LinkState state);
const char* to_string(LinkEvent::Kind kind);
const char* to_string(DropCause cause);

class LinkHealth {
 public:
  /// Events kept per link; later ones are counted only.
  static constexpr std::size_t kMaxEvents = 32;

  /// @param joining an agent (re)starting into a running group begins with every edge dropped,
  /// so it and its neighbours readmit each other alike. @throws FieldError (FailurePolicy::check).
  LinkHealth(const FailurePolicy& policy, double dt, bool joining);

  /// Once per control step at time t. `staleness`: how long the delay operator has had no new
  /// data [s] (NaN: nothing arrived yet); `alive`: DDS liveliness of the sender; `heard`: the
  /// sender's newest output lists this agent (true when the sender does not receive from us).
  /// Returns the edge's weight in [0, 1].
  double update(double t, double staleness, bool alive, bool heard);

  double weight() const { return weight_; }
  LinkState state() const { return state_; }
  /// What this agent tells the sender: the edge is not dropped here, or its data is fresh again.
  bool hears() const { return hears_; }

  const std::array<LinkEvent, kMaxEvents>& events() const { return events_; }
  std::size_t event_count() const { return std::min(event_total_, kMaxEvents); }
  std::size_t event_total() const { return event_total_; }
  long count(LinkEvent::Kind kind) const { return counts_[static_cast<int>(kind)]; }
  /// Control time spent dropped (weight 0 after the first arrival) [s].
  double dropped_seconds() const { return dropped_seconds_; }

 private:
  /// The state machine of the header's comment, one step.
  void advance(double t, double staleness, bool fresh, bool alive, bool heard);
  void log(double t, LinkEvent::Kind kind, DropCause cause = DropCause::kNone);

  FailurePolicy policy_;
  double dt_;
  double ramp_;  ///< weight change per step
  LinkState state_;
  double weight_ = 0.0;
  bool hears_;
  double ready_since_ = -1.0;  ///< dropped: since when fresh, alive and heard; -1: not now
  double dropped_seconds_ = 0.0;
  std::array<LinkEvent, kMaxEvents> events_{};
  std::size_t event_total_ = 0;
  std::array<long, 4> counts_{};
};

}  // namespace tasksync
