// The netem shim alone: what it releases, when, in which order, and what it refuses.

#include "tasksync/netem/shim.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <tuple>
#include <utility>
#include <vector>

namespace tasksync::netem {
namespace {

/// Records every delivered sample.
struct Collector {
  std::vector<TimedSample<int>> delivered;
  auto sink() {
    return [this](const TimedSample<int>& s) { delivered.push_back(s); };
  }
  std::vector<long> steps() const {
    std::vector<long> out;
    for (const auto& s : delivered) out.push_back(s.step);
    return out;
  }
};

TEST(Shim, ReleasesInDueOrderWhenDue) {
  Shim<double> shim(8);
  EXPECT_TRUE(shim.hold(1, 0.001, 0.30, 1.0));
  EXPECT_TRUE(shim.hold(2, 0.002, 0.10, 2.0));
  EXPECT_TRUE(shim.hold(3, 0.003, 0.20, 3.0));
  std::vector<long> released;
  auto collect = [&](const TimedSample<double>& s) { released.push_back(s.step); };
  EXPECT_EQ(shim.release(0.05, collect), 0);
  EXPECT_EQ(shim.release(0.25, collect), 2);
  EXPECT_EQ(released, (std::vector<long>{2, 3}));
  EXPECT_EQ(shim.release(1.0, collect), 1);
  EXPECT_EQ(shim.held(), 0u);
}

// Random dues released by a 1 ms clock: each call must deliver exactly the samples whose due lies
// in (previous now, now], earliest first, ties by step; the expectation is a plain sort.
TEST(Shim, MatchesASortedScheduleUnderRandomDelays) {
  constexpr int kSamples = 300;
  std::mt19937 engine(7);
  std::uniform_real_distribution<double> delay(0.0, 0.08);
  Shim<int> shim(kSamples);
  std::vector<std::pair<double, long>> expected;  // (due, step)
  for (long k = 0; k < kSamples; ++k) {
    const double send_time = 1e-3 * static_cast<double>(k / 3);  // three samples per send instant
    // Dues on a 0.5 ms grid, so that ties occur and the tie rule is exercised.
    const double due = send_time + 0.5e-3 * std::round(delay(engine) / 0.5e-3);
    ASSERT_TRUE(shim.hold(k, send_time, due, static_cast<int>(k)));
    expected.emplace_back(due, k);
  }
  std::sort(expected.begin(), expected.end());
  Collector collector;
  auto next = expected.begin();
  double previous = -1.0;
  for (int tick = 0; tick <= 300; ++tick) {
    const double now = 1e-3 * tick;
    const std::size_t before = collector.delivered.size();
    const int count = shim.release(now, collector.sink());
    auto end = std::find_if(next, expected.end(), [&](const auto& e) { return e.first > now; });
    ASSERT_EQ(count, end - next) << "at t = " << now;
    for (std::size_t i = before; i < collector.delivered.size(); ++i, ++next) {
      const TimedSample<int>& s = collector.delivered[i];
      EXPECT_EQ(s.step, next->second) << "at t = " << now;
      EXPECT_EQ(s.due, next->first);
      EXPECT_GT(s.due, previous);  // not released by an earlier call
      EXPECT_LE(s.due, now);       // never early
    }
    EXPECT_EQ(shim.held(), static_cast<std::size_t>(expected.end() - next));
    previous = now;
  }
  EXPECT_EQ(shim.held(), 0u);
  EXPECT_EQ(collector.delivered.size(), static_cast<std::size_t>(kSamples));
}

TEST(Shim, ReleasesExactlyAtTheDueTime) {
  Shim<int> shim(4);
  const double due = 0.1 + 0.2;  // not exactly 0.3 in binary: the comparison is with due itself
  ASSERT_TRUE(shim.hold(1, 0.0, due, 10));
  Collector collector;
  EXPECT_EQ(shim.release(std::nextafter(due, 0.0), collector.sink()), 0);
  EXPECT_EQ(shim.held(), 1u);
  EXPECT_EQ(shim.release(due, collector.sink()), 1);
  ASSERT_EQ(collector.delivered.size(), 1u);
  EXPECT_EQ(collector.delivered[0].value, 10);
}

TEST(Shim, DeliversEveryFieldAsHeld) {
  Shim<int> shim(2);
  ASSERT_TRUE(shim.hold(42, 0.125, 0.375, -7));
  Collector collector;
  shim.release(1.0, collector.sink());
  ASSERT_EQ(collector.delivered.size(), 1u);
  const TimedSample<int>& s = collector.delivered[0];
  EXPECT_EQ(std::tie(s.step, s.send_time, s.due, s.value), std::make_tuple(42L, 0.125, 0.375, -7));
}

// A full shim drops the new sample (and only it); a release makes room again.
TEST(Shim, RefusesBeyondCapacity) {
  Shim<int> shim(3);
  ASSERT_TRUE(shim.hold(1, 0.0, 0.30, 1));
  ASSERT_TRUE(shim.hold(2, 0.0, 0.10, 2));
  ASSERT_TRUE(shim.hold(3, 0.0, 0.20, 3));
  EXPECT_FALSE(shim.hold(4, 0.0, 0.05, 4));  // refused though it is due first
  EXPECT_EQ(shim.held(), 3u);
  Collector collector;
  EXPECT_EQ(shim.release(0.15, collector.sink()), 1);  // sample 2
  EXPECT_TRUE(shim.hold(5, 0.15, 0.25, 5));
  EXPECT_FALSE(shim.hold(6, 0.15, 0.25, 6));
  EXPECT_EQ(shim.release(1.0, collector.sink()), 3);
  EXPECT_EQ(collector.steps(), (std::vector<long>{2, 3, 5, 1}));
}

TEST(Shim, ZeroCapacityRefusesEverything) {
  Shim<int> shim(0);
  EXPECT_FALSE(shim.hold(1, 0.0, 0.0, 1));
  Collector collector;
  EXPECT_EQ(shim.release(1.0, collector.sink()), 0);
}

// The shim does not judge lateness: a sample whose due has passed is held and goes out at the next
// release, ahead of anything due later.
TEST(Shim, LateSampleIsHeldAndReleasedAtTheNextCall) {
  Shim<int> shim(4);
  Collector collector;
  ASSERT_TRUE(shim.hold(1, 0.0, 0.50, 1));
  EXPECT_EQ(shim.release(0.40, collector.sink()), 0);
  EXPECT_TRUE(shim.hold(2, 0.0, 0.10, 2));  // due 0.3 s before the last release
  EXPECT_EQ(shim.release(0.41, collector.sink()), 1);
  EXPECT_EQ(collector.steps(), (std::vector<long>{2}));
  EXPECT_EQ(shim.release(0.50, collector.sink()), 1);
  EXPECT_EQ(collector.steps(), (std::vector<long>{2, 1}));
}

// Duplicates are the jitter buffer's business: the shim passes both copies on.
TEST(Shim, PassesDuplicatesOn) {
  Shim<int> shim(4);
  ASSERT_TRUE(shim.hold(5, 0.005, 0.20, 50));
  ASSERT_TRUE(shim.hold(5, 0.005, 0.20, 50));
  ASSERT_TRUE(shim.hold(5, 0.005, 0.12, 51));  // a copy that took a faster path
  Collector collector;
  EXPECT_EQ(shim.release(0.2, collector.sink()), 3);
  EXPECT_EQ(collector.steps(), (std::vector<long>{5, 5, 5}));
  EXPECT_EQ(collector.delivered[0].value, 51);
  EXPECT_EQ(shim.held(), 0u);
}

// Equal dues go out by step, whatever order they were held in.
TEST(Shim, EqualDuesGoOutByStep) {
  Shim<int> shim(4);
  for (long step : {9L, 3L, 7L, 1L}) ASSERT_TRUE(shim.hold(step, 0.0, 0.25, 0));
  Collector collector;
  EXPECT_EQ(shim.release(0.25, collector.sink()), 4);
  EXPECT_EQ(collector.steps(), (std::vector<long>{1, 3, 7, 9}));
}

}  // namespace
}  // namespace tasksync::netem
