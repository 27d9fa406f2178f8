// Jitter buffer properties over seeded random arrival orders, duplicates and losses, fed through
// the shim as AgentNode feeds it (the shim alone: shim_test.cpp).

#include "tasksync/netem/jitter_buffer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "tasksync/netem/delay_statistics.hpp"
#include "tasksync/netem/shim.hpp"

namespace tasksync::netem {
namespace {

constexpr double kDt = 0.001;

/// Feeds 5000 samples with random delays (reordering), duplicates and losses through the shim into
/// a buffer, reading it every step; checks the properties the controller relies on. Returns the
/// largest dT^/dt of what was read.
double check_properties(const JitterBufferOptions& options, unsigned seed) {
  std::mt19937 engine(seed);
  std::normal_distribution<double> jitter(0.0, 0.02);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  constexpr std::size_t kCapacity = 400;
  Shim<double> shim(2 * kCapacity);
  JitterBuffer<double> buffer(options, kCapacity);
  double last_send_time_read = -1.0;
  long read_ok = 0;
  MaxRate rate;
  for (long k = 0; k < 5000; ++k) {
    const double t = k * kDt;
    if (u(engine) > 0.05) {  // 5 % lost
      const double due = t + 0.2 + std::clamp(jitter(engine), -0.06, 0.06);
      const int copies = u(engine) < 0.03 ? 2 : 1;
      for (int c = 0; c < copies; ++c) EXPECT_TRUE(shim.hold(k, t, due, t));  // value = send time
    }
    shim.release(t, [&](const TimedSample<double>& s) { buffer.push(s.step, s.send_time, s.value, t); });
    double value = 0.0, delay = 0.0;
    if (!buffer.read(t, value, delay)) continue;
    rate.add(t, delay);
    EXPECT_LE(buffer.samples_held(), kCapacity);
    ++read_ok;
    // The value read stands for send time t - delay (value = send time, linear in time).
    EXPECT_NEAR(value, t - delay, 1e-9);
    if (!options.arrival_order) {
      EXPECT_GE(value, last_send_time_read - 1e-12) << "went back in send time at " << t;
    }
    EXPECT_LE(delay, options.max_age + 1e-12);
    EXPECT_GE(delay, 0.2 - 0.06 - 1e-12);
    last_send_time_read = value;
  }
  EXPECT_GT(read_ok, 4500);
  EXPECT_LE(shim.held(), 2 * kCapacity);
  return rate.max();
}

// Never going back in send time means T^ grows at most as fast as time: dT^/dt <= 1.
TEST(JitterBuffer, SampleAndHoldNeverGoesBack) { EXPECT_LE(check_properties({}, 1), 1.0 + 1e-9); }

TEST(JitterBuffer, FixedPlayoutWithInterpolationNeverGoesBack) {
  JitterBufferOptions o;
  o.playout_delay = 0.27;
  o.interpolate = true;
  EXPECT_LE(check_properties(o, 2), 1.0 + 1e-9);
}

TEST(JitterBuffer, AdaptivePlayoutNeverGoesBackAndKeepsItsRate) {
  JitterBufferOptions o;
  o.adaptive = true;
  o.playout_delay = 0.01;
  o.interpolate = true;
  o.max_rate = 0.5;
  EXPECT_LE(check_properties(o, 3), 1.0 + 1e-9);
}

TEST(JitterBuffer, AgeCapTurnsStaleValuesIntoGaps) {
  JitterBufferOptions o;
  o.max_age = 0.25;
  EXPECT_LE(check_properties(o, 4), 1.0 + 1e-9);
  JitterBuffer<double> buffer(o, 8);
  buffer.push(0, 0.0, 0.0, 0.1);
  double value = 0, delay = 0;
  EXPECT_TRUE(buffer.read(0.2, value, delay));
  EXPECT_FALSE(buffer.read(0.3, value, delay));  // 0.3 s old > cap
  EXPECT_EQ(buffer.gaps(), 1);
}

TEST(JitterBuffer, DropsDuplicatesAndLateSamples) {
  JitterBuffer<double> buffer({}, 8);
  EXPECT_EQ(buffer.push(5, 0.005, 5, 0.1), JitterBuffer<double>::Push::kAccepted);
  EXPECT_EQ(buffer.push(5, 0.005, 5, 0.1), JitterBuffer<double>::Push::kDuplicate);
  double value = 0, delay = 0;
  ASSERT_TRUE(buffer.read(0.1, value, delay));
  EXPECT_EQ(value, 5);
  EXPECT_EQ(buffer.push(3, 0.003, 3, 0.1), JitterBuffer<double>::Push::kLate);  // older than played
  EXPECT_EQ(buffer.push(7, 0.007, 7, 0.1), JitterBuffer<double>::Push::kAccepted);
}

TEST(JitterBuffer, InterpolatesAtThePlayoutHorizon) {
  JitterBufferOptions o;
  o.playout_delay = 0.1;
  o.interpolate = true;
  JitterBuffer<double> buffer(o, 8);
  buffer.push(0, 0.0, 10.0, 0.05);
  buffer.push(10, 0.01, 20.0, 0.06);
  double value = 0, delay = 0;
  ASSERT_TRUE(buffer.read(0.104, value, delay));  // horizon 0.004: 40 % of the way
  EXPECT_NEAR(value, 14.0, 1e-12);
  EXPECT_NEAR(delay, 0.1, 1e-12);
}

TEST(JitterBuffer, ArrivalOrderReceiverGoesBackInSendTime) {
  JitterBufferOptions o;
  o.arrival_order = true;
  JitterBuffer<double> buffer(o, 8);
  double value = 0, delay = 0;
  MaxRate rate;
  buffer.push(9, 0.009, 9, 0.2);
  ASSERT_TRUE(buffer.read(0.2, value, delay));
  rate.add(0.2, delay);
  buffer.push(4, 0.004, 4, 0.201);  // a reordered, older sample arrives after a newer one
  ASSERT_TRUE(buffer.read(0.201, value, delay));
  rate.add(0.201, delay);
  EXPECT_EQ(value, 4);
  EXPECT_GT(rate.max(), 1.0);  // T^ jumped by 6 ms in 1 ms: eq. 22 broken
}

}  // namespace
}  // namespace tasksync::netem
