// The coordinator's view of the links in use: changes, connectivity and balance of what is left,
// and the warning when a change cuts the graph.

#include "tasksync/distributed/live_graph.hpp"

#include <gtest/gtest.h>

#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

/// The scenario index of link from -> to (agent ids).
int link(const Scenario& s, int from, int to) {
  for (std::size_t l = 0; l < s.links.size(); ++l) {
    if (s.agents[s.links[l].from].id == from && s.agents[s.links[l].to].id == to) return static_cast<int>(l);
  }
  ADD_FAILURE() << "no link " << from << "->" << to;
  return -1;
}

// The paper's ring 1 - 2 - 3 - 4 - 1, every link both ways.
class LiveGraphTest : public ::testing::Test {
 protected:
  const Scenario s_ = load_scenario(test::scenario_path("paper-sim-sync.yaml"));
  LiveGraph graph_{s_};

  void all_in_use(double t) {
    for (std::size_t l = 0; l < s_.links.size(); ++l) EXPECT_FALSE(graph_.observe(static_cast<int>(l), true, t));
  }
};

TEST_F(LiveGraphTest, FirstUseIsNoChange) {
  EXPECT_FALSE(graph_.observe(link(s_, 1, 2), false, 0.0));  // not yet in use: not dropped
  all_in_use(0.001);
  const nlohmann::json j = graph_.to_json();
  EXPECT_EQ(j["changes_total"], 0);
  EXPECT_TRUE(j["changes"].empty());
  EXPECT_TRUE(j["links_down_at_end"].empty());
}

TEST_F(LiveGraphTest, ADropInTheRingUnbalancesItAndASecondIntoOneAgentCutsIt) {
  all_in_use(0.0);
  // Without 1->2 agent 1 sends to 4 only but hears 2 and 4: unbalanced, still connected.
  EXPECT_FALSE(graph_.observe(link(s_, 1, 2), false, 1.5));
  EXPECT_FALSE(graph_.observe(link(s_, 1, 2), false, 1.6));  // no change
  // Without 3->2 as well nothing reaches agent 2.
  const auto warning = graph_.observe(link(s_, 3, 2), false, 2.25);
  ASSERT_TRUE(warning);
  EXPECT_NE(warning->find("t = 2.250 s: link 3->2 dropped; the live graph is not strongly connected"),
            std::string::npos) << *warning;
  EXPECT_FALSE(graph_.observe(link(s_, 1, 2), true, 3.0));
  const nlohmann::json j = graph_.to_json();
  ASSERT_EQ(j["changes_total"], 3);
  const nlohmann::json expected = nlohmann::json::parse(R"([
    {"t": 1.5, "from": 1, "to": 2, "live": false, "strongly_connected": true, "balanced": false},
    {"t": 2.25, "from": 3, "to": 2, "live": false, "strongly_connected": false, "balanced": false},
    {"t": 3.0, "from": 1, "to": 2, "live": true, "strongly_connected": true, "balanced": false}])");
  EXPECT_EQ(j["changes"], expected);
  EXPECT_EQ(j["links_down_at_end"], nlohmann::json::parse("[[3, 2]]"));
}

TEST_F(LiveGraphTest, KeepsTheFirstChangesAndCountsAll) {
  all_in_use(0.0);
  const int l = link(s_, 4, 1);
  const long flips = LiveGraph::kMaxChanges + 45;  // odd: it ends dropped
  for (long i = 0; i < flips; ++i) graph_.observe(l, i % 2 == 1, 0.001 * static_cast<double>(i));
  const nlohmann::json j = graph_.to_json();
  EXPECT_EQ(j["changes_total"], flips);
  EXPECT_EQ(j["changes"].size(), static_cast<std::size_t>(LiveGraph::kMaxChanges));
  EXPECT_EQ(j["links_down_at_end"], nlohmann::json::parse("[[4, 1]]"));  // the last flip dropped it
}

}  // namespace
}  // namespace tasksync
