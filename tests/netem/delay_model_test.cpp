#include "tasksync/netem/delay_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tasksync::netem {
namespace {

TEST(DelayModel, PaperSinusoid) {
  const DelayModel t12(0.6, {{0.5, 0.5}});
  EXPECT_DOUBLE_EQ(t12.at(0.0), 0.6);
  EXPECT_NEAR(t12.at(M_PI), 0.6 + 0.5, 1e-15);  // sin(pi/2)
  EXPECT_DOUBLE_EQ(t12.lower_bound(), 0.1);
  EXPECT_DOUBLE_EQ(t12.upper_bound(), 1.1);
  EXPECT_DOUBLE_EQ(t12.rate_bound(), 0.25);
  EXPECT_DOUBLE_EQ(t12.mean(), 0.6);
}

TEST(DelayModel, RateBoundHoldsForSums) {
  const DelayModel model(1.0, {{0.3, 2.0, 0.1}, {0.2, 0.7, 1.0}});
  double max_rate = 0.0;
  for (double t = 0.0; t < 50.0; t += 1e-3) {
    max_rate = std::max(max_rate, std::abs(model.at(t + 1e-6) - model.at(t - 1e-6)) / 2e-6);
    ASSERT_GE(model.at(t), model.lower_bound() - 1e-12);
    ASSERT_LE(model.at(t), model.upper_bound() + 1e-12);
  }
  EXPECT_LE(max_rate, model.rate_bound() + 1e-6);
  EXPECT_GT(max_rate, 0.9 * model.rate_bound());  // and the bound is not loose here
}

TEST(DelayModel, ConstantHasNoRate) {
  const DelayModel constant(0.25);
  EXPECT_DOUBLE_EQ(constant.at(123.0), 0.25);
  EXPECT_DOUBLE_EQ(constant.rate_bound(), 0.0);
}

TEST(DelayModel, RejectsNegativeOrNonFiniteDelays) {
  EXPECT_THROW(DelayModel(0.1, {{0.2, 1.0}}), std::invalid_argument);
  EXPECT_THROW(DelayModel(-0.1), std::invalid_argument);
  EXPECT_THROW(DelayModel(std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace tasksync::netem
