#include "tasksync/control/graph.hpp"

#include <gtest/gtest.h>

namespace tasksync {
namespace {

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

}  // namespace
}  // namespace tasksync
