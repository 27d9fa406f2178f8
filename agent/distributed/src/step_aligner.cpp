#include "tasksync/distributed/step_aligner.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "tasksync/distributed/wire.hpp"

namespace tasksync {

StepAligner::StepAligner(const Scenario& scenario, bool realtime, SteadyClock::duration lost_after, Record record)
    : s_(scenario), record_(std::move(record)), n_(scenario.agents.size()),
      // Real time: the agents' lead over each other, a telemetry batch either side (an agent's
      // steps arrive a batch at a time), and at least a second. The virtual clock: the whole
      // run. Its agents' steps are never further apart than max_step_lead, but their telemetry
      // in flight adds to that without bound (a ring of lead + 2 batches gave up steps of
      // paper-sim-delay25 that were still coming); rows are pooled, so memory follows the
      // actual spread either way.
      capacity_(static_cast<std::size_t>(
          realtime ? std::max(max_step_lead(scenario, Pacing::kRealtime) + 2 * wire::kStepsPerTelemetryBatch,
                              std::lround(1.0 / scenario.dt) + 1)
                   : scenario.steps() + 1)),
      ring_(capacity_), last_heard_(n_), finished_(n_, false), gaps_(n_), realtime_(realtime),
      lost_after_(lost_after),
      // Real time gives up on a step after a second (the ring holds more); the virtual clock
      // never does (its ring holds the run), so a step is recorded once every agent sent it.
      lag_(realtime ? std::lround(1.0 / scenario.dt) : static_cast<long>(capacity_)) {}

StepAligner::Row& StepAligner::row(long step) {
  std::unique_ptr<Row>& row = ring_[static_cast<std::size_t>(step) % capacity_];
  if (row) return *row;
  if (spare_.empty()) {
    row = std::make_unique<Row>();
    row->steps.resize(n_);
    row->has.assign(n_, false);
  } else {
    row = std::move(spare_.back());
    spare_.pop_back();
  }
  return *row;
}

bool StepAligner::complete(long step) const {
  const Row* pending = ring_[static_cast<std::size_t>(step) % capacity_].get();
  return pending && pending->filled == n_;
}

void StepAligner::release(long step) {
  std::unique_ptr<Row>& row = ring_[static_cast<std::size_t>(step) % capacity_];
  if (!row) return;
  std::fill(row->has.begin(), row->has.end(), false);
  row->filled = 0;
  spare_.push_back(std::move(row));
}

bool StepAligner::file(const StepTelemetry& step, SteadyClock::time_point now) {
  const int agent = wire::agent_index(s_, step.agent);
  assert(agent >= 0 && "decode_step admits only the scenario's agents");
  if (resuming_ && !resume_from(step, agent, now)) return false;
  if (step.step < next_step_) {
    if (step.step >= resumed_at_) ++dropped_;  // before: what a restarted coordinator chose not to record
    return false;
  }
  last_heard_[agent] = now;
  newest_ = std::max(newest_, step.step);
  // Steps that far behind cannot complete any more.
  while (!resuming_ && next_step_ + lag_ <= newest_) record_next();
  Row& pending = row(step.step);
  if (pending.has[agent]) {
    ++dropped_;  // a second copy of a step
    return false;
  }
  pending.steps[agent] = step;
  pending.has[agent] = true;
  ++pending.filled;
  while (!resuming_ && next_step_ <= newest_ && complete(next_step_)) record_next();
  return true;
}

void StepAligner::finished(int index, SteadyClock::time_point now) {
  finished_[index] = true;
  last_heard_[index] = now;
}

void StepAligner::record_without_silent(SteadyClock::time_point now, SteadyClock::duration quiet) {
  if (resuming_ || next_step_ > s_.steps() || next_step_ > newest_) return;
  const Row* pending = ring_[static_cast<std::size_t>(next_step_) % capacity_].get();
  for (std::size_t a = 0; a < n_; ++a) {
    const bool waited_for = !pending || !pending->has[a];
    if (waited_for && now - last_heard_[a] < quiet) return;
    if (!waited_for && !finished_[a]) return;
  }
  while (next_step_ <= newest_) record_next();
}

std::vector<int> StepAligner::silent_unfinished(SteadyClock::time_point now, SteadyClock::duration quiet) const {
  std::vector<int> out;
  for (std::size_t a = 0; a < n_; ++a) {
    if (!finished_[a] && now - last_heard_[a] >= quiet) out.push_back(static_cast<int>(a));
  }
  return out;
}

bool StepAligner::all_finished() const {
  return std::all_of(finished_.begin(), finished_.end(), [](bool f) { return f; });
}

/// While resuming: notes where each agent is. Recording starts two telemetry batches past the
/// furthest first step heard, from where every agent's batches arrive whole; it is settled once
/// every agent has been heard from (or, in real time, lost_after_ after the first). Returns
/// whether `step` is at or past that start.
bool StepAligner::resume_from(const StepTelemetry& step, int agent, SteadyClock::time_point now) {
  if (first_heard_.empty()) {
    first_heard_.assign(n_, -1);
    resume_started_ = now;
  }
  if (first_heard_[agent] < 0) first_heard_[agent] = step.step;
  const long furthest = *std::max_element(first_heard_.begin(), first_heard_.end());
  const long start = std::min(s_.steps(), furthest + 2 * wire::kStepsPerTelemetryBatch);
  for (; next_step_ < start; ++next_step_) release(next_step_);  // what was kept of steps now before the start
  resumed_at_ = next_step_;
  const bool everyone = std::count(first_heard_.begin(), first_heard_.end(), -1) == 0;
  if (everyone || (realtime_ && now - resume_started_ > lost_after_)) resuming_ = false;
  return step.step >= next_step_;
}

/// Records next_step_ with whatever arrived; an agent missing from it enters its gap.
void StepAligner::record_next() {
  Row& pending = row(next_step_);
  const double t = next_step_ * s_.dt;
  for (std::size_t a = 0; a < n_; ++a) {
    if (pending.has[a]) continue;
    StepTelemetry& hole = pending.steps[a];
    hole.agent = s_.agents[a].id;
    hole.step = next_step_;
    hole.t = t;
    hole.xd = s_.trajectory.at(t).x;
    hole.present = false;
    auto& gaps = gaps_[a];
    if (!gaps.empty() && std::abs(gaps.back().second - (t - s_.dt)) < 0.5 * s_.dt) gaps.back().second = t;
    else gaps.emplace_back(t, t);
  }
  record_(pending.steps);
  release(next_step_);
  ++next_step_;
}

}  // namespace tasksync
