// eq. 17 and eq. 25 against hand-computed values, and the balanced-graph identity of Theorem 1.

#include "tasksync/control/sync_law.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "eigen_compare.hpp"
#include "tasksync/control/graph.hpp"

namespace tasksync {
namespace {

VecX vec2(double a, double b) {
  VecX v(2);
  v << a, b;
  return v;
}

TEST(SyncLaw, Eq17SumsDifferences) {
  const std::vector<NeighbourOutput> nb{{vec2(1.0, 2.0), 0.25}, {vec2(-1.0, 0.5), 0.25}};
  const VecX tau = sync_torque(SyncLaw::kOutput, 10.0, vec2(0.5, 0.5), nb);
  EXPECT_TRUE(test::matrices_near(tau, vec2(10 * (0.5 - 1.5), 10 * (1.5 + 0.0)), 1e-14));
}

TEST(SyncLaw, Eq25WeightsDelayedAndOwnOutputs) {
  const std::vector<NeighbourOutput> nb{{vec2(1.0, 2.0), 0.25}};
  const VecX tau = sync_torque(SyncLaw::kDelayCompensated, 10.0, vec2(0.4, -0.2), nb);
  // Ks (d^2 r_j - (d^2/2 + 1/2) r_i) with d^2 = 0.25: coefficient 0.625 on r_i.
  EXPECT_TRUE(test::matrices_near(tau, vec2(10 * (0.25 - 0.625 * 0.4), 10 * (0.5 + 0.625 * 0.2)), 1e-14));
}

TEST(SyncLaw, Eq25WithUnitGainEqualsEq17) {
  const std::vector<NeighbourOutput> nb{{vec2(1.0, 2.0), 1.0}, {vec2(3.0, -1.0), 1.0}};
  EXPECT_TRUE(test::matrices_near(sync_torque(SyncLaw::kDelayCompensated, 3.0, vec2(0.1, 0.2), nb),
                                  sync_torque(SyncLaw::kOutput, 3.0, vec2(0.1, 0.2), nb), 1e-14));
  EXPECT_TRUE(test::matrices_near(sync_torque(SyncLaw::kNone, 3.0, vec2(0.1, 0.2), nb), vec2(0, 0), 0.0));
}

TEST(SyncLaw, AnEdgesWeightScalesItsWholeTermAndZeroRemovesIt) {
  const VecX r_i = vec2(0.4, -0.2);
  for (const SyncLaw law : {SyncLaw::kOutput, SyncLaw::kDelayCompensated}) {
    const std::vector<NeighbourOutput> full{{vec2(1.0, 2.0), 0.25, 1.0}, {vec2(-3.0, 0.5), 0.5, 1.0}};
    const std::vector<NeighbourOutput> faded{{vec2(1.0, 2.0), 0.25, 0.3}, {vec2(-3.0, 0.5), 0.5, 0.0}};
    const std::vector<NeighbourOutput> first_only{full[0]};
    EXPECT_TRUE(test::matrices_near(sync_torque(law, 7.0, r_i, faded), 0.3 * sync_torque(law, 7.0, r_i, first_only),
                                    1e-14));
  }
}

// Theorem 1's proof: on a balanced graph sum_i r_i^T tau_i = -Ks/2 sum_links |r_j - r_i|^2.
TEST(SyncLaw, Eq17IsDissipativeOnBalancedGraph) {
  const CommunicationGraph ring({1, 2, 3, 4}, {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {0, 2}, {2, 0}});
  ASSERT_FALSE(ring.balance_violation());
  test::RandomStates random(31);
  std::vector<VecX> r;
  for (int i = 0; i < 4; ++i) r.push_back(random.vector(2, 1.0).head(2));
  const double ks = 2.5;
  double power = 0.0, expected = 0.0;
  for (int i = 0; i < 4; ++i) {
    std::vector<NeighbourOutput> nb;
    for (int link : ring.incoming(i)) nb.push_back({r[ring.links()[link].from], 1.0});
    power += r[i].dot(sync_torque(SyncLaw::kOutput, ks, r[i], nb));
  }
  for (const DirectedLink& l : ring.links()) expected -= 0.5 * ks * (r[l.from] - r[l.to]).squaredNorm();
  EXPECT_NEAR(power, expected, 1e-12);
  EXPECT_LT(power, 0.0);
}

}  // namespace
}  // namespace tasksync
