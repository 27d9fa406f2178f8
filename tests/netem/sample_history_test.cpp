#include "tasksync/netem/sample_history.hpp"

#include <gtest/gtest.h>

namespace tasksync::netem {
namespace {

constexpr double kNoGapLimit = std::numeric_limits<double>::infinity();

TEST(SampleHistory, InterpolatesLinearSignalsExactly) {
  SampleHistory<double> h(100);
  for (int k = 0; k < 50; ++k) h.push(k * 0.01, 3.0 * k * 0.01 - 1.0);
  for (double t = 0.0; t <= 0.49; t += 0.0037) EXPECT_NEAR(h.at(t), 3.0 * t - 1.0, 1e-12) << t;
  EXPECT_DOUBLE_EQ(h.at(0.2), 3.0 * 0.2 - 1.0);  // on a sample
}

TEST(SampleHistory, HoldsEndsOutsideTheKeptRange) {
  SampleHistory<double> h(10);
  h.push(0.0, 5.0);
  h.push(1.0, 7.0);
  double stands_for = -1.0;
  EXPECT_DOUBLE_EQ(h.at(-0.3, kNoGapLimit, &stands_for), 5.0);  // r_j(0) before t = 0
  EXPECT_DOUBLE_EQ(stands_for, 0.0);
  EXPECT_DOUBLE_EQ(h.at(2.0, kNoGapLimit, &stands_for), 7.0);
  EXPECT_DOUBLE_EQ(stands_for, 1.0);
  EXPECT_DOUBLE_EQ(h.at(0.5, kNoGapLimit, &stands_for), 6.0);
  EXPECT_DOUBLE_EQ(stands_for, 0.5);
}

TEST(SampleHistory, HoldsTheSampleBeforeAGapInsteadOfInterpolatingAcrossIt) {
  SampleHistory<double> h(10);
  h.push(0.00, 1.0);
  h.push(0.01, 2.0);  // then nothing for 0.5 s
  h.push(0.51, 52.0);
  h.push(0.52, 53.0);
  double stands_for = -1.0;
  EXPECT_DOUBLE_EQ(h.at(0.3, 0.05, &stands_for), 2.0);
  EXPECT_DOUBLE_EQ(stands_for, 0.01);
  EXPECT_NEAR(h.at(0.3), 31.0, 1e-12);  // without a limit: across the gap
  EXPECT_NEAR(h.at(0.005, 0.05, &stands_for), 1.5, 1e-12);  // short gaps still interpolate
  EXPECT_DOUBLE_EQ(stands_for, 0.005);
  EXPECT_NEAR(h.at(0.515, 0.05), 52.5, 1e-12);
}

TEST(SampleHistory, OverwritesTheOldestWhenFull) {
  SampleHistory<double> h(4);
  for (int k = 0; k < 10; ++k) h.push(k, 10.0 * k);
  EXPECT_EQ(h.size(), 4u);
  EXPECT_DOUBLE_EQ(h.time(0), 6.0);
  EXPECT_DOUBLE_EQ(h.at(7.5), 75.0);
  EXPECT_DOUBLE_EQ(h.at(0.0), 60.0);  // older than kept: the oldest kept
}

}  // namespace
}  // namespace tasksync::netem
