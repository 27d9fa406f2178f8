#include "tasksync/runtime/link_health.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tasksync {
namespace {

constexpr double kDt = 0.001;
const double kNothing = std::nan("");

/// Steps a LinkHealth through control time with one kind of evidence at a time.
class Stepper {
 public:
  explicit Stepper(bool joining = false, FailurePolicy policy = {}) : policy(policy), health(policy, kDt, joining) {}
  /// Advances `seconds` of control steps; `stale_from`: the time new data stopped (NaN: fresh).
  double run(double seconds, double stale_from = std::nan(""), bool alive = true, bool heard = true) {
    const long steps = std::lround(seconds / kDt);
    for (long i = 0; i < steps; ++i, ++k) {
      const double t = k * kDt;
      health.update(t, std::isnan(stale_from) ? 0.0 : std::max(0.0, t - stale_from), alive, heard);
    }
    return health.weight();
  }
  double now() const { return k * kDt; }

  FailurePolicy policy;
  LinkHealth health;
  long k = 0;
};

TEST(LinkHealth, StartsAtFullWeightOnTheFirstSampleAndIgnoresLivelinessBeforeIt) {
  Stepper s;
  s.health.update(0.0, kNothing, false, true);  // DDS has not matched yet: not evidence
  EXPECT_EQ(s.health.state(), LinkState::kWaiting);
  EXPECT_EQ(s.health.weight(), 0.0);
  EXPECT_TRUE(s.health.hears());
  s.k = 1;
  EXPECT_EQ(s.run(1.0), 1.0);
  EXPECT_EQ(s.health.state(), LinkState::kLive);
  EXPECT_EQ(s.health.event_total(), 0u);
}

TEST(LinkHealth, HoldsThroughTheDeadlineThenFadesLinearlyAndRecoversAtTheSameRate) {
  Stepper s;
  s.run(1.0);
  const double silent_at = s.now();
  // Within the deadline nothing changes.
  EXPECT_EQ(s.run(s.policy.deadline - kDt / 2, silent_at), 1.0);
  EXPECT_EQ(s.health.state(), LinkState::kLive);
  // Past it: one event, then the weight falls by dt / fade per step.
  s.run(0.1, silent_at);
  ASSERT_EQ(s.health.state(), LinkState::kSilent);
  ASSERT_EQ(s.health.count(LinkEvent::Kind::kDeadlineMissed), 1);
  const LinkEvent missed = s.health.events()[0];
  EXPECT_NEAR(missed.t - silent_at, s.policy.deadline, 1.5 * kDt);
  const double faded_for = s.now() - missed.t;
  EXPECT_NEAR(s.health.weight(), 1.0 - faded_for / s.policy.fade, 1e-9);
  // Fresh again before drop_after: back up at the same rate, no drop.
  const double low = s.health.weight();
  s.run(0.05);
  EXPECT_EQ(s.health.state(), LinkState::kLive);
  EXPECT_NEAR(s.health.weight(), low + 0.05 / s.policy.fade, 1e-9);
  EXPECT_EQ(s.health.count(LinkEvent::Kind::kRecovered), 1);
  EXPECT_EQ(s.run(1.0), 1.0);
  EXPECT_EQ(s.health.count(LinkEvent::Kind::kDropped), 0);
}

TEST(LinkHealth, TellsTheNeighbourItIsHeardUnlessDroppedAndStale) {
  Stepper s;
  s.run(1.0);
  const double silent_at = s.now();
  s.run(0.2, silent_at);
  ASSERT_EQ(s.health.state(), LinkState::kSilent);
  EXPECT_TRUE(s.health.hears());  // a passing deadline miss must not make the neighbour drop us
  s.run(1.0, silent_at);
  ASSERT_EQ(s.health.state(), LinkState::kDropped);
  EXPECT_FALSE(s.health.hears());  // a drop is mirrored
  s.run(kDt);
  EXPECT_TRUE(s.health.hears());  // fresh again: the neighbour may readmit us as we readmit it
  EXPECT_EQ(s.health.state(), LinkState::kDropped);
}

TEST(LinkHealth, DropsOnStalenessLivelinessOrThePeerWithTheCauseLogged) {
  {
    Stepper s;
    s.run(1.0);
    const double silent_at = s.now();
    s.run(1.0, silent_at);
    ASSERT_EQ(s.health.state(), LinkState::kDropped);
    const LinkEvent drop = s.health.events()[1];
    EXPECT_EQ(drop.kind, LinkEvent::Kind::kDropped);
    EXPECT_EQ(drop.cause, DropCause::kStale);
    EXPECT_NEAR(drop.t - silent_at, s.policy.drop_after, 1.5 * kDt);
    EXPECT_EQ(s.health.weight(), 0.0);
    EXPECT_FALSE(s.health.hears());
  }
  {
    Stepper s;
    s.run(1.0);
    s.run(kDt, kNothing, /*alive=*/false);
    EXPECT_EQ(s.health.state(), LinkState::kDropped);  // at once, from full weight
    EXPECT_EQ(s.health.events()[0].cause, DropCause::kLiveliness);
    EXPECT_TRUE(s.health.hears());  // its data was still fresh: the neighbour may hear of it
  }
  {
    Stepper s;
    s.run(1.0);
    s.run(kDt, kNothing, true, /*heard=*/false);
    EXPECT_EQ(s.health.state(), LinkState::kDropped);
    EXPECT_EQ(s.health.events()[0].cause, DropCause::kPeer);
  }
}

TEST(LinkHealth, ReadmitsOnlyAfterFreshAliveAndHeardForTheWholeReadmitTime) {
  Stepper s;
  s.run(1.0);
  s.run(0.01, kNothing, false);
  ASSERT_EQ(s.health.state(), LinkState::kDropped);
  // Alive and fresh but not heard, then an interruption: the clock restarts each time.
  s.run(0.5, kNothing, true, false);
  s.run(s.policy.readmit_after * 0.8);
  s.run(kDt, kNothing, false);
  const double ready_from = s.now();
  s.run(s.policy.readmit_after * 0.8);
  EXPECT_EQ(s.health.state(), LinkState::kDropped);
  const double dropped_before = s.health.dropped_seconds();
  s.run(s.policy.readmit_after);
  ASSERT_EQ(s.health.state(), LinkState::kLive);
  ASSERT_EQ(s.health.count(LinkEvent::Kind::kReadmitted), 1);
  const LinkEvent readmitted = s.health.events()[s.health.event_count() - 1];
  EXPECT_NEAR(readmitted.t - ready_from, s.policy.readmit_after, 1.5 * kDt);
  EXPECT_GT(s.health.dropped_seconds(), dropped_before);
  // The weight comes back from 0 over `fade`, not in one step.
  EXPECT_NEAR(s.health.weight(), (s.now() - readmitted.t) / s.policy.fade, 2 * kDt / s.policy.fade);
  EXPECT_EQ(s.run(s.policy.fade + kDt), 1.0);
}

TEST(LinkHealth, AJoiningAgentStartsDroppedAndReadmitsLikeItsNeighbours) {
  Stepper s(/*joining=*/true);
  EXPECT_EQ(s.health.state(), LinkState::kDropped);
  EXPECT_FALSE(s.health.hears());
  s.health.update(0.0, kNothing, true, true);
  EXPECT_FALSE(s.health.hears());
  s.run(s.policy.readmit_after + 2 * kDt);
  EXPECT_EQ(s.health.state(), LinkState::kLive);
  EXPECT_TRUE(s.health.hears());
}

TEST(LinkHealth, KeepsTheFirstEventsAndCountsTheRest) {
  FailurePolicy policy;
  Stepper s(false, policy);
  s.run(0.1);
  for (int i = 0; i < 40; ++i) {
    s.run(policy.deadline * 2, s.now());
    s.run(0.01);
  }
  EXPECT_EQ(s.health.count(LinkEvent::Kind::kDeadlineMissed), 40);
  EXPECT_EQ(s.health.count(LinkEvent::Kind::kRecovered), 40);
  EXPECT_EQ(s.health.event_total(), 80u);
  EXPECT_EQ(s.health.event_count(), LinkHealth::kMaxEvents);
}

}  // namespace
}  // namespace tasksync
