#include "tasksync/netem/delay_statistics.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace tasksync::netem {
namespace {

TEST(DelayStatistics, EmptyGivesNaN) {
  const DelayStatistics stats;
  EXPECT_EQ(stats.count(), 0u);
  EXPECT_TRUE(std::isnan(stats.mean()));
  EXPECT_TRUE(std::isnan(stats.max()));
  EXPECT_TRUE(std::isnan(stats.quantile(0.5)));
}

TEST(DelayStatistics, QuantilesMatchSortedSamplesWithinBinResolution) {
  std::mt19937 engine(51);
  std::lognormal_distribution<double> dist(std::log(0.02), 0.8);  // delays around 20 ms
  DelayStatistics stats;
  std::vector<double> all;
  for (int k = 0; k < 100000; ++k) {
    const double d = dist(engine);
    stats.add(d);
    all.push_back(d);
  }
  std::sort(all.begin(), all.end());
  for (double p : {0.01, 0.1, 0.5, 0.9, 0.99, 0.999}) {
    const double exact = all[static_cast<size_t>(p * (all.size() - 1))];
    EXPECT_NEAR(stats.quantile(p), exact, 0.03 * exact) << "p = " << p;
  }
  double sum = 0.0;
  for (double d : all) sum += d;
  EXPECT_NEAR(stats.mean(), sum / all.size(), 1e-12);
  EXPECT_DOUBLE_EQ(stats.max(), all.back());
  EXPECT_DOUBLE_EQ(stats.min(), all.front());
  EXPECT_DOUBLE_EQ(stats.quantile(1.0), all.back());
}

TEST(DelayStatistics, ZeroDelaysStayZero) {
  DelayStatistics stats;
  for (int k = 0; k < 10; ++k) stats.add(0.0);
  EXPECT_DOUBLE_EQ(stats.quantile(0.5), 0.0);
  EXPECT_DOUBLE_EQ(stats.max(), 0.0);
}

}  // namespace
}  // namespace tasksync::netem
