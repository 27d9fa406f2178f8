#pragma once
// The coordinator's step alignment: the agents' telemetry arrives per agent, in batches and out
// of step with each other; the run's metrics want every agent's telemetry of one step at once,
// step after step. A step an agent never sends (it was down) is recorded without it once it
// cannot come any more, and the gap is kept (docs/reliability.md).
//
// Pure logic: times come in as arguments, so tests set them.

#include <chrono>
#include <functional>
#include <memory>
#include <span>
#include <utility>
#include <vector>

#include "tasksync/runtime/agent_node.hpp"

namespace tasksync {

class StepAligner {
 public:
  using SteadyClock = std::chrono::steady_clock;
  /// Receives every agent's telemetry of one step, in scenario order (RunRecorder::record).
  using Record = std::function<void(std::span<const StepTelemetry>)>;

  /// @param realtime under the real-time clock a step is also given up on once the newest step
  ///        heard is a second ahead of it; under the virtual clock never (the ring spans the
  ///        whole run): only the agents' silence (record_without_silent) records a step without them.
  /// @param lost_after while resuming, how long after the first step heard the agents not heard
  ///        from are taken to be down (real time).
  StepAligner(const Scenario& scenario, bool realtime, SteadyClock::duration lost_after, Record record);

  /// A restarted coordinator: the first steps heard set where recording starts.
  void resume() { resuming_ = true; }
  /// The first step recorded after resume() (0 without).
  long resumed_at() const { return resumed_at_; }

  /// Files one agent's step (decoded and checked: a known agent, a step of the run) heard at
  /// `now`; records every step that is then complete, in order. @return whether it was kept:
  /// false for a second copy, a step already recorded, or one before where a resume starts.
  bool file(const StepTelemetry& step, SteadyClock::time_point now);
  /// Agent `index` (scenario order) sent its final report at `now`.
  void finished(int index, SteadyClock::time_point now);

  /// Real time: when the agents that the next step still waits for have been silent for `quiet`
  /// and every other agent has finished, records the steps heard so far without them.
  void record_without_silent(SteadyClock::time_point now, SteadyClock::duration quiet);
  /// Agents (scenario indices) not finished that have sent nothing for `quiet` before `now`.
  std::vector<int> silent_unfinished(SteadyClock::time_point now, SteadyClock::duration quiet) const;
  bool all_finished() const;

  /// Steps the ring holds: the newest step heard may be this far ahead of the oldest incomplete.
  long ring_steps() const { return static_cast<long>(capacity_); }
  /// The first step not yet recorded.
  long next_step() const { return next_step_; }
  /// Steps that came twice, or after they were recorded without their agent.
  long dropped() const { return dropped_; }
  /// Per agent (scenario order): the [from, to] control times of the steps recorded without it.
  const std::vector<std::vector<std::pair<double, double>>>& gaps() const { return gaps_; }

 private:
  /// One pending step: every agent's telemetry of it, and which arrived.
  struct Row {
    std::vector<StepTelemetry> steps;  ///< per agent, scenario order
    std::vector<bool> has;             ///< per agent: its step arrived
    std::size_t filled = 0;            ///< agents arrived
  };
  bool resume_from(const StepTelemetry& step, int agent, SteadyClock::time_point now);
  /// The row of `step`, taken from the spares (or made) when the step has none yet.
  Row& row(long step);
  /// Every agent's telemetry of `step` arrived.
  bool complete(long step) const;
  /// Gives the row of `step` back to the spares.
  void release(long step);
  void record_next();

  const Scenario& s_;
  Record record_;
  std::size_t n_, capacity_;
  /// By step % capacity_: the pending steps. Rows exist only for steps something arrived for, so
  /// memory follows the agents' actual spread, not the bound the ring is sized for.
  std::vector<std::unique_ptr<Row>> ring_;
  std::vector<std::unique_ptr<Row>> spare_;  ///< rows of recorded steps, for reuse
  std::vector<SteadyClock::time_point> last_heard_;  ///< per agent: its newest telemetry
  std::vector<bool> finished_;                 ///< per agent: its final report arrived
  std::vector<std::vector<std::pair<double, double>>> gaps_;
  bool realtime_;
  SteadyClock::duration lost_after_;
  long lag_;  ///< steps the newest may run ahead of the oldest incomplete one
  long next_step_ = 0, newest_ = -1, dropped_ = 0;
  bool resuming_ = false;
  long resumed_at_ = 0;
  std::vector<long> first_heard_;  ///< while resuming: per agent, the first step heard, or -1
  SteadyClock::time_point resume_started_;
};

}  // namespace tasksync
