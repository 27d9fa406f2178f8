#include "tasksync/control/graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <numeric>

namespace tasksync {
namespace {

std::vector<int> ids(int n) {
  std::vector<int> out(n);
  std::iota(out.begin(), out.end(), 1);
  return out;
}

/// Both directions of every pair in `pairs`.
std::vector<DirectedLink> undirected(const std::vector<std::pair<int, int>>& pairs) {
  std::vector<DirectedLink> links;
  for (const auto& [a, b] : pairs) {
    links.push_back({a, b});
    links.push_back({b, a});
  }
  return links;
}

std::vector<std::pair<int, int>> ring_pairs(int n) {
  std::vector<std::pair<int, int>> pairs;
  for (int i = 0; i < n; ++i) pairs.emplace_back(i, (i + 1) % n);
  return pairs;
}

TEST(CommunicationGraph, UndirectedRingIsBalancedAndStronglyConnected) {
  const CommunicationGraph g({1, 2, 3, 4}, {{0, 1}, {1, 0}, {1, 2}, {2, 1}, {2, 3}, {3, 2}, {3, 0}, {0, 3}});
  EXPECT_FALSE(g.balance_violation());
  EXPECT_FALSE(g.connectivity_violation());
  EXPECT_EQ(g.neighbour_pairs().size(), 4u);
  EXPECT_EQ(g.incoming(0).size(), 2u);
}

TEST(CommunicationGraph, DirectedCycleIsBalanced) {
  const CommunicationGraph g({1, 2, 3}, {{0, 1}, {1, 2}, {2, 0}});
  EXPECT_FALSE(g.balance_violation());
  EXPECT_FALSE(g.connectivity_violation());
}

TEST(CommunicationGraph, DirectedPathIsNeitherBalancedNorStronglyConnected) {
  const CommunicationGraph g({1, 2, 3}, {{0, 1}, {1, 2}});
  ASSERT_TRUE(g.balance_violation());
  EXPECT_NE(g.balance_violation()->find("agent 1"), std::string::npos);
  ASSERT_TRUE(g.connectivity_violation());
}

TEST(CommunicationGraph, TwoSeparateRingsAreBalancedButNotConnected) {
  const CommunicationGraph g({7, 8, 9, 10}, {{0, 1}, {1, 0}, {2, 3}, {3, 2}});
  EXPECT_FALSE(g.balance_violation());
  ASSERT_TRUE(g.connectivity_violation());
  EXPECT_NE(g.connectivity_violation()->find("agent 9"), std::string::npos);
}

TEST(CommunicationGraph, RejectsMalformedLinks) {
  EXPECT_THROW(CommunicationGraph({1, 2}, {{0, 0}}), std::invalid_argument);
  EXPECT_THROW(CommunicationGraph({1, 2}, {{0, 1}, {0, 1}}), std::invalid_argument);
  EXPECT_THROW(CommunicationGraph({1, 2}, {{0, 2}}), std::invalid_argument);
}

// Closed forms of the unit-weight Laplacian spectrum (e.g. Mohar, "The Laplacian spectrum of
// graphs", 1991): cycle C_N 2 - 2 cos(2 pi k / N), path P_N 2 - 2 cos(pi k / N), K_N {0, N},
// star {0, 1, N}.
TEST(CommunicationGraph, UndirectedRingLambda2AndDiameter) {
  for (int n : {3, 4, 5, 8, 16, 33}) {
    const CommunicationGraph g(ids(n), undirected(ring_pairs(n)));
    EXPECT_NEAR(g.algebraic_connectivity(), 2.0 - 2.0 * std::cos(2.0 * std::numbers::pi / n), 1e-10) << n;
    EXPECT_EQ(g.diameter(), n / 2) << n;
  }
}

TEST(CommunicationGraph, DirectedRingSymmetrizesToHalfTheUndirectedRing) {
  for (int n : {3, 4, 7, 12}) {
    std::vector<DirectedLink> links;
    for (const auto& [a, b] : ring_pairs(n)) links.push_back({a, b});
    const CommunicationGraph g(ids(n), links);
    // (L + L^T)/2 of the directed cycle is half the undirected cycle's Laplacian.
    EXPECT_NEAR(g.algebraic_connectivity(), 1.0 - std::cos(2.0 * std::numbers::pi / n), 1e-10) << n;
    EXPECT_EQ(g.diameter(), n - 1) << n;
  }
}

TEST(CommunicationGraph, CompleteGraphLambda2IsN) {
  for (int n : {2, 3, 6, 10}) {
    std::vector<std::pair<int, int>> pairs;
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) pairs.emplace_back(a, b);
    }
    const CommunicationGraph g(ids(n), undirected(pairs));
    EXPECT_NEAR(g.algebraic_connectivity(), n, 1e-10) << n;
    EXPECT_EQ(g.diameter(), 1) << n;
  }
}

TEST(CommunicationGraph, StarLambda2IsOne) {
  for (int n : {3, 5, 9}) {
    std::vector<std::pair<int, int>> pairs;
    for (int leaf = 1; leaf < n; ++leaf) pairs.emplace_back(0, leaf);
    const CommunicationGraph g(ids(n), undirected(pairs));
    EXPECT_NEAR(g.algebraic_connectivity(), 1.0, 1e-10) << n;
    EXPECT_EQ(g.diameter(), 2) << n;
  }
}

TEST(CommunicationGraph, PathLambda2AndDiameter) {
  for (int n : {2, 4, 9}) {
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i + 1 < n; ++i) pairs.emplace_back(i, i + 1);
    const CommunicationGraph g(ids(n), undirected(pairs));
    EXPECT_NEAR(g.algebraic_connectivity(), 2.0 - 2.0 * std::cos(std::numbers::pi / n), 1e-10) << n;
    EXPECT_EQ(g.diameter(), n - 1) << n;
  }
}

TEST(CommunicationGraph, DisconnectedGraphHasNoDiameterAndZeroLambda2) {
  const CommunicationGraph g({7, 8, 9, 10}, {{0, 1}, {1, 0}, {2, 3}, {3, 2}});
  EXPECT_FALSE(g.strongly_connected());
  EXPECT_TRUE(g.balanced());
  EXPECT_NEAR(g.algebraic_connectivity(), 0.0, 1e-12);
  EXPECT_FALSE(g.diameter());
  const CommunicationGraph path({1, 2, 3}, {{0, 1}, {1, 2}});  // weakly connected only
  EXPECT_FALSE(path.diameter());
  EXPECT_FALSE(path.balanced());
}

TEST(CommunicationGraph, SingleAgent) {
  const CommunicationGraph g({5}, {});
  EXPECT_TRUE(g.strongly_connected());
  EXPECT_EQ(g.algebraic_connectivity(), 0.0);
  EXPECT_EQ(g.diameter(), 0);
}

}  // namespace
}  // namespace tasksync
