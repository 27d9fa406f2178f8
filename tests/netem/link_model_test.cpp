// Each link model's statistics against its parameters, over seeded draws (tolerances: several
// standard errors of the estimate), and the deterministic parts exactly.

#include "tasksync/netem/link_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace tasksync::netem {
namespace {

constexpr long kSamples = 200000;
constexpr double kDt = 0.001;

LinkModelSpec constant_delay(double delay) {
  LinkModelSpec spec;
  spec.delay = DelayModel(delay);
  spec.seed = 42;
  return spec;
}

TEST(LinkModel, DueTimeSolvesTheReceiveTimeDefinition) {
  LinkModelSpec spec;
  spec.delay = DelayModel(0.6, {{0.5, 0.5}});  // T12 of the paper
  LinkModel model(spec);
  for (double s : {0.0, 1.3, 4.0, 17.2}) {
    const double due = model.fate(static_cast<long>(s / kDt), s).due;
    EXPECT_NEAR(due - spec.delay.at(due), s, 1e-12) << s;  // t - T(t) = send time
  }
}

TEST(LinkModel, BernoulliLossRateMatches) {
  LinkModelSpec spec = constant_delay(0.1);
  spec.loss = {LossModel::Kind::kBernoulli, 0.05};
  LinkModel model(spec);
  long lost = 0;
  for (long k = 0; k < kSamples; ++k) lost += model.fate(k, k * kDt).lost ? 1 : 0;
  const double rate = static_cast<double>(lost) / kSamples;
  EXPECT_NEAR(rate, 0.05, 4 * std::sqrt(0.05 * 0.95 / kSamples));
}

TEST(LinkModel, GilbertElliottMatchesItsStationaryLossAndBursts) {
  LinkModelSpec spec = constant_delay(0.1);
  spec.loss.kind = LossModel::Kind::kGilbertElliott;
  spec.loss.good_to_bad = 0.01;
  spec.loss.bad_to_good = 0.2;
  spec.loss.loss_in_good = 0.0;
  spec.loss.loss_in_bad = 1.0;
  LinkModel model(spec);
  long lost = 0, bursts = 0;
  bool previous = false;
  for (long k = 0; k < kSamples; ++k) {
    const bool now = model.fate(k, k * kDt).lost;
    lost += now ? 1 : 0;
    bursts += now && !previous ? 1 : 0;
    previous = now;
  }
  // Stationary P(bad) = p / (p + r) = 0.01 / 0.21; mean burst length 1 / r = 5.
  EXPECT_NEAR(static_cast<double>(lost) / kSamples, 0.01 / 0.21, 0.006);
  EXPECT_NEAR(static_cast<double>(lost) / bursts, 5.0, 0.4);
}

TEST(LinkModel, NormalJitterHasItsSigmaAndBound) {
  LinkModelSpec spec = constant_delay(0.5);
  spec.jitter = {JitterModel::Kind::kNormal, 0.02, 2.0, 0.06, 0.0};
  LinkModel model(spec);
  double sum = 0, sum_sq = 0, extreme = 0;
  for (long k = 0; k < kSamples; ++k) {
    const double j = model.fate(k, k * kDt).due - (k * kDt + 0.5);
    sum += j;
    sum_sq += j * j;
    extreme = std::max(extreme, std::abs(j));
  }
  const double mean = sum / kSamples, sigma = std::sqrt(sum_sq / kSamples - mean * mean);
  EXPECT_NEAR(mean, 0.0, 4 * 0.02 / std::sqrt(kSamples));
  EXPECT_NEAR(sigma, 0.02 * 0.987, 0.0005);  // clipping at 3 sigma removes 1.3 % of the variance
  EXPECT_LE(extreme, 0.06 + 1e-12);
  EXPECT_GT(extreme, 0.055);
}

TEST(LinkModel, CorrelatedJitterHasItsLagOneCorrelation) {
  LinkModelSpec spec = constant_delay(0.5);
  spec.jitter = {JitterModel::Kind::kUniform, 0.01, 2.0, 0.05, 0.6};
  LinkModel model(spec);
  double previous = 0, sum_xy = 0, sum_sq = 0;
  for (long k = 0; k < kSamples; ++k) {
    const double j = model.fate(k, k * kDt).due - (k * kDt + 0.5);
    if (k > 0) sum_xy += j * previous;
    sum_sq += j * j;
    previous = j;
  }
  // j_k = rho e_{k-1} + sqrt(1 - rho^2) e_k: lag-1 correlation rho sqrt(1 - rho^2) = 0.48.
  EXPECT_NEAR(sum_xy / sum_sq, 0.6 * 0.8, 0.01);
}

TEST(LinkModel, ParetoJitterIsNonNegativeAndBounded) {
  LinkModelSpec spec = constant_delay(0.2);
  spec.jitter = {JitterModel::Kind::kPareto, 0.005, 3.0, 0.1, 0.0};
  LinkModel model(spec);
  double sum = 0;
  for (long k = 0; k < kSamples; ++k) {
    const double j = model.fate(k, k * kDt).due - (k * kDt + 0.2);
    ASSERT_GE(j, -1e-12);
    ASSERT_LE(j, 0.1 + 1e-12);
    sum += j;
  }
  // E[x_m (U^(-1/a) - 1)] = x_m / (a - 1) = 2.5 ms (the bound clips a negligible tail).
  EXPECT_NEAR(sum / kSamples, 0.0025, 0.0001);
}

TEST(LinkModel, PartitionDropsExactlyTheScheduledWindow) {
  LinkModelSpec spec = constant_delay(0.1);
  spec.faults = {{LinkFault::Kind::kDown, 2.0, 3.0, 0.0}};
  LinkModel model(spec);
  for (long k = 0; k < 5000; ++k) {
    const double s = k * kDt;
    EXPECT_EQ(model.fate(k, s).lost, s >= 2.0 && s <= 3.0) << s;
  }
}

TEST(LinkModel, DelayStepAddsDuringItsWindow) {
  LinkModelSpec spec = constant_delay(0.1);
  spec.faults = {{LinkFault::Kind::kDelayStep, 5.0, 6.0, 0.25}};
  LinkModel model(spec);
  EXPECT_NEAR(model.fate(1000, 1.0).due, 1.1, 1e-12);
  EXPECT_NEAR(model.fate(5000, 5.0).due, 5.35, 1e-12);  // due 5.35 lies in the window
  EXPECT_NEAR(model.fate(7000, 7.0).due, 7.1, 1e-12);
}

TEST(LinkModel, DuplicationAndReorderingRatesMatch) {
  LinkModelSpec spec = constant_delay(0.1);
  spec.duplicate_probability = 0.02;
  spec.reorder.probability = 0.1;
  spec.reorder.delay = 0.05;
  LinkModel model(spec);
  long duplicated = 0, held_back = 0;
  for (long k = 0; k < kSamples; ++k) {
    const Arrival a = model.fate(k, k * kDt);
    duplicated += a.copies == 2 ? 1 : 0;
    held_back += a.due > k * kDt + 0.1 + 1e-9 ? 1 : 0;
  }
  EXPECT_NEAR(static_cast<double>(duplicated) / kSamples, 0.02, 4 * std::sqrt(0.02 * 0.98 / kSamples));
  EXPECT_NEAR(static_cast<double>(held_back) / kSamples, 0.1, 4 * std::sqrt(0.1 * 0.9 / kSamples));
}

TEST(LinkModel, FateDependsOnlyOnSeedAndStep) {
  LinkModelSpec spec = constant_delay(0.3);
  spec.jitter = {JitterModel::Kind::kNormal, 0.01, 2.0, 0.03, 0.3};
  spec.loss = {LossModel::Kind::kBernoulli, 0.1};
  LinkModel all(spec), sparse(spec);
  for (long k = 0; k < 1000; ++k) {
    const Arrival a = all.fate(k, k * kDt);
    if (k % 7 != 0) continue;  // the second model never sees the other steps
    const Arrival b = sparse.fate(k, k * kDt);
    EXPECT_EQ(a.lost, b.lost);
    EXPECT_EQ(a.due, b.due);
  }
  spec.seed = 43;
  LinkModel other(spec);
  int differ = 0;
  for (long k = 0; k < 100; ++k) differ += all.fate(2000 + k, 2 + k * kDt).due != other.fate(2000 + k, 2 + k * kDt).due;
  EXPECT_GT(differ, 90);
}

TEST(LinkModel, RejectsBadParameters) {
  LinkModelSpec spec = constant_delay(0.1);
  spec.loss = {LossModel::Kind::kBernoulli, 1.5};
  EXPECT_THROW(LinkModel{spec}, std::invalid_argument);
  spec = constant_delay(0.1);
  spec.jitter = {JitterModel::Kind::kNormal, 0.01, 2.0, 0.0, 0.0};
  EXPECT_THROW(LinkModel{spec}, std::invalid_argument);
}

TEST(DelayModelTrace, ReplaysWithInterpolation) {
  const DelayModel trace = DelayModel::from_trace({{0.0, 0.1}, {1.0, 0.3}, {3.0, 0.2}});
  EXPECT_DOUBLE_EQ(trace.at(-1.0), 0.1);
  EXPECT_DOUBLE_EQ(trace.at(0.5), 0.2);
  EXPECT_DOUBLE_EQ(trace.at(2.0), 0.25);
  EXPECT_DOUBLE_EQ(trace.at(9.0), 0.2);
  EXPECT_DOUBLE_EQ(trace.rate_bound(), 0.2);
  EXPECT_DOUBLE_EQ(trace.lower_bound(), 0.1);
  EXPECT_DOUBLE_EQ(trace.upper_bound(), 0.3);
  EXPECT_NEAR(trace.mean(), (0.2 * 1.0 + 0.25 * 2.0) / 3.0, 1e-15);
  EXPECT_THROW(DelayModel::from_trace({{1.0, 0.1}, {1.0, 0.2}}), std::invalid_argument);
  EXPECT_THROW(DelayModel::from_trace({{0.0, -0.1}}), std::invalid_argument);
}

}  // namespace
}  // namespace tasksync::netem
