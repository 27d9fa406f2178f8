// AgentNode's receive side under the failure policy (docs/reliability.md): what a joining node
// tells its neighbours, and the age it reports for a stand-in sample.

#include "tasksync/runtime/agent_node.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "run_helpers.hpp"

namespace tasksync {
namespace {

bool hears(const OutputSample& out, int id) {
  return std::count(out.hears.begin(), out.hears.begin() + out.hears_count, id) > 0;
}

// Found by the fuzzer: a neighbour ahead of this agent's clock (a sample sent after t stands in
// for r_j(t - T)) made the effective delay negative.
TEST(AgentNode, AStandInFromAheadOfTheClockIsUsedAtAgeZero) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-sync.yaml"));  // no delay
  AgentNode node(s, 0, Pacing::kLockStep);
  OutputSample own, ahead;
  StepTelemetry telemetry;
  ASSERT_EQ(node.begin_step(10, own), StepStatus::kOk);
  AgentNode sender(s, 1, Pacing::kLockStep);
  ASSERT_EQ(sender.begin_step(500, ahead), StepStatus::kOk);
  node.receive(node.slot_of(sender.id()), ahead);
  node.finish_step(10, true, telemetry);
  EXPECT_EQ(telemetry.effective_delay[0], 0.0);
  EXPECT_GT(telemetry.link_weight[0], 0.0);  // arrived, so the edge is live
}

// A restarted agent hears nobody, so that nobody readmits it, until its own tracking error is
// below failure.rejoin_tracking_error; a node that starts with the run hears every neighbour.
TEST(AgentNode, AJoiningNodeHearsNobodyUntilItIsOnItsPath) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-sync.yaml"));
  OutputSample out;
  AgentNode starting(s, 0, Pacing::kRealtime);
  ASSERT_EQ(starting.begin_step(0, out), StepStatus::kOk);
  EXPECT_TRUE(starting.in_graph());
  EXPECT_EQ(out.hears_count, 2);
  EXPECT_TRUE(hears(out, starting.links()[0].sender()) && hears(out, starting.links()[1].sender()));

  AgentNode joining(s, 0, Pacing::kRealtime, /*joining=*/true);
  ASSERT_EQ(joining.begin_step(0, out), StepStatus::kOk);  // q0 is far off Xd(0)
  EXPECT_GT((joining.core().state().x - s.trajectory.at(0.0).x).norm(), s.failure.rejoin_tracking_error);
  EXPECT_FALSE(joining.in_graph());
  EXPECT_EQ(out.hears_count, 0);

  // With the threshold above its error, the same node enters at once and hears no one yet only
  // because nothing has arrived from its neighbours (its edges start dropped).
  const Scenario lenient = load_scenario(test::scenario_path("paper-sim-sync.yaml"),
                                         {"failure.rejoin_tracking_error=10"});
  AgentNode entering(lenient, 0, Pacing::kRealtime, /*joining=*/true);
  ASSERT_EQ(entering.begin_step(0, out), StepStatus::kOk);
  EXPECT_TRUE(entering.in_graph());
  EXPECT_EQ(out.hears_count, 0);
  EXPECT_EQ(entering.links()[0].health().state(), LinkState::kDropped);
}

}  // namespace
}  // namespace tasksync
