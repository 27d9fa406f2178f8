// The coordinator's step alignment over explicit times: complete steps in order, gaps for
// silent agents, the real-time rule, and where a restarted coordinator starts recording.

#include "tasksync/distributed/step_aligner.hpp"

#include <gtest/gtest.h>

#include "runtime/run_helpers.hpp"
#include "tasksync/distributed/wire.hpp"

namespace tasksync {
namespace {

using namespace std::chrono_literals;
using Time = StepAligner::SteadyClock::time_point;

/// One recorded step: its index and, per agent in scenario order, whether it was present.
struct Recorded {
  long step;
  std::vector<bool> present;
};

class StepAlignerTest : public ::testing::Test {
 protected:
  // No delays: the agents lead each other by a few steps only.
  const Scenario s_ = load_scenario(test::scenario_path("paper-sim-sync.yaml"), {"duration=5"});
  std::vector<Recorded> recorded_;
  StepAligner::Record record_ = [this](std::span<const StepTelemetry> agents) {
    Recorded r{agents.front().step, {}};
    for (const StepTelemetry& a : agents) {
      EXPECT_EQ(a.step, r.step);
      r.present.push_back(a.present);
    }
    recorded_.push_back(r);
  };

  static StepTelemetry step_of(int agent_id, long step) {
    StepTelemetry t;
    t.agent = agent_id;
    t.step = step;
    t.t = step * 1e-3;
    return t;
  }
  /// Files `step` of every agent but `except` (an id), all at `now`.
  static void file_all(StepAligner& aligner, long step, Time now, int except = 0) {
    for (const int id : {1, 2, 3, 4}) {
      if (id != except) aligner.file(step_of(id, step), now);
    }
  }
};

TEST_F(StepAlignerTest, RecordsEachStepOnceEveryAgentSentItInStepOrder) {
  StepAligner aligner(s_, false, 2s, record_);
  const Time now{};
  // Agent 1 runs three steps ahead; the others send step 1 before step 0.
  for (long k = 0; k < 3; ++k) EXPECT_TRUE(aligner.file(step_of(1, k), now));
  for (const int id : {2, 3, 4}) aligner.file(step_of(id, 1), now);
  EXPECT_TRUE(recorded_.empty());  // step 0 still waits for agents 2 to 4
  for (const int id : {2, 3}) aligner.file(step_of(id, 0), now);
  EXPECT_TRUE(recorded_.empty());
  aligner.file(step_of(4, 0), now);
  ASSERT_EQ(recorded_.size(), 2u);  // step 0, then step 1 which was complete already
  EXPECT_EQ(recorded_[0].step, 0);
  EXPECT_EQ(recorded_[1].step, 1);
  EXPECT_EQ(recorded_[1].present, std::vector<bool>(4, true));
  EXPECT_EQ(aligner.next_step(), 2);
  EXPECT_EQ(aligner.dropped(), 0);
  EXPECT_TRUE(aligner.gaps()[0].empty());
}

// Telemetry comes a batch at a time: one agent's whole batch before the others' is no gap, even
// where the agents' lead (max_step_lead) is shorter than a batch.
TEST_F(StepAlignerTest, AWholeBatchOfOneAgentAheadOfTheOthersIsNoGap) {
  ASSERT_LT(max_step_lead(s_, Pacing::kVirtual), wire::kStepsPerTelemetryBatch);
  StepAligner aligner(s_, false, 2s, record_);
  const Time now{};
  for (const int id : {1, 2, 3, 4}) {
    for (long k = 0; k < wire::kStepsPerTelemetryBatch; ++k) aligner.file(step_of(id, k), now);
  }
  ASSERT_EQ(recorded_.size(), static_cast<std::size_t>(wire::kStepsPerTelemetryBatch));
  for (const Recorded& r : recorded_) EXPECT_EQ(r.present, std::vector<bool>(4, true)) << "step " << r.step;
  for (const auto& gaps : aligner.gaps()) EXPECT_TRUE(gaps.empty());
}

TEST_F(StepAlignerTest, CountsSecondCopiesAndStepsAlreadyRecorded) {
  StepAligner aligner(s_, false, 2s, record_);
  const Time now{};
  EXPECT_TRUE(aligner.file(step_of(2, 0), now));
  EXPECT_FALSE(aligner.file(step_of(2, 0), now));
  file_all(aligner, 0, now, 2);
  ASSERT_EQ(recorded_.size(), 1u);
  EXPECT_FALSE(aligner.file(step_of(3, 0), now));
  EXPECT_EQ(aligner.dropped(), 2);
}

// Virtual clock: the ring spans the run, so no step that may still come is given up; a step
// waited for is given up once the newest is a whole ring ahead of it (here in a ring shortened
// by a step past the run, as only a forged step can be).
TEST_F(StepAlignerTest, ASilentAgentsStepsAreRecordedWithoutItWhenTheRingIsFull) {
  StepAligner aligner(s_, false, 2s, record_);
  const Time now{};
  const long ring = aligner.ring_steps();
  EXPECT_EQ(ring, s_.steps() + 1);
  for (long k = 0; k < ring; ++k) file_all(aligner, k, now, 3);
  EXPECT_TRUE(recorded_.empty());
  file_all(aligner, ring, now, 3);  // a ring ahead of step 0
  ASSERT_EQ(recorded_.size(), 1u);
  EXPECT_EQ(recorded_[0].present, (std::vector<bool>{true, true, false, true}));
  file_all(aligner, ring + 1, now, 3);
  ASSERT_EQ(recorded_.size(), 2u);
  // Agent 3 (index 2): one gap over both steps; its late step 0 no longer counts.
  ASSERT_EQ(aligner.gaps()[2].size(), 1u);
  EXPECT_DOUBLE_EQ(aligner.gaps()[2][0].first, 0.0);
  EXPECT_DOUBLE_EQ(aligner.gaps()[2][0].second, s_.dt);
  EXPECT_FALSE(aligner.file(step_of(3, 0), now));
  EXPECT_EQ(aligner.dropped(), 1);
}

TEST_F(StepAlignerTest, RealTimeGivesUpOnAStepOnceTheNewestIsASecondAhead) {
  StepAligner aligner(s_, true, 2s, record_);
  const Time now{};
  const long second = 1000;  // steps of 1 ms
  for (long k = 0; k < second; ++k) file_all(aligner, k, now, 2);
  EXPECT_TRUE(recorded_.empty());
  file_all(aligner, second, now, 2);
  ASSERT_EQ(recorded_.size(), 1u);
  EXPECT_EQ(recorded_[0].present, (std::vector<bool>{true, false, true, true}));
}

TEST_F(StepAlignerTest, RealTimeRecordsWithoutAnAgentSilentForTheQuietTimeOnceTheOthersFinished) {
  StepAligner aligner(s_, true, 2s, record_);
  const Time t0 = Time{} + 100s;
  file_all(aligner, 0, t0);  // agent 4's last step
  for (long k = 1; k < 5; ++k) file_all(aligner, k, t0, 4);
  for (const int index : {0, 1, 2}) aligner.finished(index, t0);
  ASSERT_EQ(recorded_.size(), 1u);
  aligner.record_without_silent(t0 + 1s, 2s);
  EXPECT_EQ(recorded_.size(), 1u);  // agent 4 silent for 1 s only
  EXPECT_EQ(aligner.silent_unfinished(t0 + 1s, 2s), std::vector<int>{});
  aligner.record_without_silent(t0 + 2s, 2s);
  ASSERT_EQ(recorded_.size(), 5u);
  EXPECT_EQ(recorded_[4].present, (std::vector<bool>{true, true, true, false}));
  EXPECT_EQ(aligner.silent_unfinished(t0 + 2s, 2s), std::vector<int>{3});
  EXPECT_FALSE(aligner.all_finished());
}

TEST_F(StepAlignerTest, RealTimeWaitsWhileAnAgentThatSentTheStepHasNotFinished) {
  StepAligner aligner(s_, true, 2s, record_);
  const Time t0 = Time{} + 100s;
  file_all(aligner, 0, t0, 4);
  aligner.finished(0, t0);
  aligner.record_without_silent(t0 + 10s, 2s);
  EXPECT_TRUE(recorded_.empty());  // agents 2 and 3 are still running
}

// A restarted coordinator records from two batches past the furthest first step heard, once
// every agent has been heard from; what it skipped is not counted as dropped.
TEST_F(StepAlignerTest, AResumeStartsTwoBatchesPastTheFurthestFirstStep) {
  StepAligner aligner(s_, false, 2s, record_);
  aligner.resume();
  const Time now{};
  const long furthest = 300;
  const long start = furthest + 2 * 20;
  aligner.file(step_of(1, 290), now);
  aligner.file(step_of(2, furthest), now);
  aligner.file(step_of(3, 295), now);
  EXPECT_TRUE(recorded_.empty());
  EXPECT_FALSE(aligner.file(step_of(4, 299), now));  // everyone heard: settled, before the start
  EXPECT_EQ(aligner.resumed_at(), start);
  for (long k = 299; k < start; ++k) file_all(aligner, k, now);
  EXPECT_TRUE(recorded_.empty());
  EXPECT_EQ(aligner.dropped(), 0);
  file_all(aligner, start, now);
  ASSERT_EQ(recorded_.size(), 1u);
  EXPECT_EQ(recorded_[0].step, start);
  EXPECT_EQ(recorded_[0].present, std::vector<bool>(4, true));
}

TEST_F(StepAlignerTest, RealTimeResumeSettlesWithoutAnAgentSilentForTheLostTime) {
  StepAligner aligner(s_, true, 2s, record_);
  aligner.resume();
  const Time t0 = Time{} + 100s;
  aligner.file(step_of(1, 100), t0);
  aligner.file(step_of(2, 100), t0 + 1s);
  aligner.file(step_of(3, 100), t0 + 3s);  // agent 4 not heard 3 s after the first: settled
  EXPECT_EQ(aligner.resumed_at(), 140);
  for (long k = 140; k < 142; ++k) file_all(aligner, k, t0 + 3s, 4);
  aligner.finished(0, t0 + 3s);
  aligner.finished(1, t0 + 3s);
  aligner.finished(2, t0 + 3s);
  aligner.record_without_silent(t0 + 6s, 2s);
  ASSERT_EQ(recorded_.size(), 2u);
  EXPECT_EQ(recorded_[0].step, 140);
  ASSERT_EQ(aligner.gaps()[3].size(), 1u);
  EXPECT_DOUBLE_EQ(aligner.gaps()[3][0].first, 140 * s_.dt);
}

}  // namespace
}  // namespace tasksync
