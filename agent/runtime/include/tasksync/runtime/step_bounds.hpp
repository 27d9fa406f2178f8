#pragma once
// How far apart the agents' steps can be, in one place: what each link's sample history must
// hold, how far ahead of its receiver a neighbour's sample may be (the wire validator's reach),
// how long the coordinator's step ring must be, and how many steps a sender may hold its outputs
// back under the virtual clock (its lookahead, as in conservative parallel discrete-event
// simulation). docs/architecture.md, "Step bounds", derives each bound.

#include <cstddef>
#include <vector>

#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

/// How the agents' steps are paced against each other.
enum class Pacing {
  kLockStep,  ///< `sim`: every agent computes step k before any computes k + 1
  kVirtual,   ///< agent processes, virtual clock: a step waits for the samples it needs
  kRealtime,  ///< agent processes on one wall clock
};

/// Under the real-time clock an agent's steps run ahead of another's only while that one's loop
/// is late (a joining agent starts at the group's current step): bounded at one second, as the
/// coordinator gives up on a step one second behind the newest [s].
inline constexpr double kRealtimeLeadSeconds = 1.0;

/// Most outputs an agent holds back under the virtual clock: 16 planar outputs (~70 bytes each)
/// still fit one RTPS fragment (1344 bytes), and per-message costs are already 16x fewer.
inline constexpr long kMaxOutputBatch = 16;

/// Steps the receiver of `link` may run past the sender: step s needs the sender's sample at
/// s - T(s dt) / dt or later (needed_step), which the sender produces when it begins that step.
/// ceil(max delay / dt) + 1, the 1 for the sample interpolation reads after the read time.
long link_lag_steps(const Scenario& scenario, const LinkSpec& link);

/// Steps the receiver of `link` always trails what it needs of the sender by: floor(min delay /
/// dt) - 1, at least 0. A sender may hold that many of its newest outputs back without making
/// the receiver wait.
long link_lookahead_steps(const Scenario& scenario, const LinkSpec& link);

/// The virtual clock's batch of agent `index`: the smallest lookahead over its outgoing links,
/// between 1 (a zero-delay link keeps lock-step) and kMaxOutputBatch; 1 for an agent that sends
/// to nobody.
long output_batch_steps(const Scenario& scenario, int index);

/// The bounds seen from one receiving agent.
class StepBounds {
 public:
  /// @param receiver scenario index of the receiving agent
  StepBounds(const Scenario& scenario, Pacing pacing, int receiver);

  /// Steps agent `sender` (scenario index) may have begun ahead of the receiver's step begun
  /// last. Lock-step: 0. Virtual clock: the shortest path from the receiver to the sender with
  /// each link weighted by link_lag_steps (every agent trails each of its in-neighbours by at most
  /// that); no path: the whole run. Real time: kRealtimeLeadSeconds. Never more than the run.
  long lead(int sender) const { return leads_[static_cast<std::size_t>(sender)]; }
  /// Samples the history of `link` (into the receiver) must hold so that no sample a later step
  /// reads is overwritten: the sender's lead, plus the link's longest delay, playout and adaptive
  /// window in steps, plus 4 for interpolation and rounding; at most the whole run.
  std::size_t history_capacity(const LinkSpec& link) const;

 private:
  const Scenario& scenario_;
  std::vector<long> leads_;  ///< per scenario index
};

/// The largest lead of any agent over any other (StepBounds::lead over every pair).
long max_step_lead(const Scenario& scenario, Pacing pacing);

}  // namespace tasksync
