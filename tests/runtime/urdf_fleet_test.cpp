// The shipped mixed URDF fleet (urdf-fleet-delay25: 2 PUMA 560 + 2 Panda, 3-D position tasks,
// eq. 25 under the paper's delays) converges: issue 18, item 4. Pair errors and final tracking
// errors are recomputed from timeseries.csv, not read from the summary; the hold margin of the
// gains from the recorded joint angles and each arm's own mass matrix.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstdio>
#include <map>
#include <memory>

#include "run_helpers.hpp"
#include "tasksync/scenario/plant_spec.hpp"

namespace tasksync {
namespace {

constexpr double kSettleBound = 1e-2;  // [m], the bound sync_settle_time is defined by (DESIGN.md)

class UrdfFleet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    runs_ = std::make_unique<test::SimRuns>();
    runs_->add("fleet", "urdf-fleet-delay25.yaml");
  }
  static void TearDownTestSuite() { runs_.reset(); }
  static std::unique_ptr<test::SimRuns> runs_;
};
std::unique_ptr<test::SimRuns> UrdfFleet::runs_;

TEST_F(UrdfFleet, SettlesUnderThePapersDelaysWithEq25) {
  const auto& run = (*runs_)["fleet"];
  const nlohmann::json& s = run.summary;
  const double end = s["duration"].get<double>();

  ASSERT_FALSE(s["sync_settle_time"].is_null());
  const double settle = s["sync_settle_time"].get<double>();
  EXPECT_LT(settle, end);

  // Per sample time, every agent's task position; then every neighbour pair's distance after settle.
  const auto& c = run.csv.columns;
  std::map<double, std::map<int, Eigen::Vector3d>> x;
  std::map<int, double> last_t, last_tracking;  // rows are in time order: the last one wins
  for (size_t k = 0; k < run.csv.rows(); ++k) {
    const int id = static_cast<int>(c.at("agent")[k]);
    const double t = c.at("t")[k];
    x[t][id] = {c.at("x0")[k], c.at("x1")[k], c.at("x2")[k]};
    const Eigen::Vector3d e = x[t][id] - Eigen::Vector3d(c.at("xd0")[k], c.at("xd1")[k], c.at("xd2")[k]);
    last_t[id] = t;
    last_tracking[id] = e.norm();
  }
  ASSERT_EQ(s["pairs"].size(), 4u);
  for (const auto& pair : s["pairs"]) {
    const int a = pair["a"].get<int>(), b = pair["b"].get<int>();
    double worst = 0.0;
    for (const auto& [t, at] : x) {
      if (t >= settle && at.count(a) && at.count(b)) worst = std::max(worst, (at.at(a) - at.at(b)).norm());
    }
    EXPECT_LT(worst, kSettleBound) << "pair " << a << "-" << b;
  }
  ASSERT_EQ(last_tracking.size(), 4u);
  for (const auto& [id, e] : last_tracking) {
    EXPECT_LT(e, kSettleBound) << "agent " << id;
    EXPECT_GT(last_t[id], end - 0.1) << "agent " << id;
  }
}

// The joint loop's damping -K_t s, held over dt, is stable per joint only while dt K_t / M_jj < 2
// (FACTS.md): checked at every recorded state of the run, with M(q) of each arm's own model.
// Prints the largest ratio per agent (docs/robots.md quotes them).
TEST_F(UrdfFleet, GainsStayInsideTheZeroOrderHoldLimitAlongTheRun) {
  const Scenario s = load_scenario(test::scenario_path("urdf-fleet-delay25.yaml"));
  const auto& c = (*runs_)["fleet"].csv.columns;
  for (const AgentSpec& agent : s.agents) {
    const std::unique_ptr<ArmModel> model = make_model(agent.plant);
    const int n = model->dof();
    VecQ largest = VecQ::Zero(n);  // per joint, over the run
    int states = 0;
    for (size_t k = 0; k < c.at("agent").size(); ++k) {
      if (static_cast<int>(c.at("agent")[k]) != agent.id) continue;
      VecQ q(n);
      for (int j = 0; j < n; ++j) q[j] = c.at("q" + std::to_string(j))[k];
      const MatQQ m = model->mass_matrix(q);
      for (int j = 0; j < n; ++j) largest[j] = std::max(largest[j], s.dt * agent.gains.kt[j] / m(j, j));
      ++states;
    }
    ASSERT_GT(states, 1000) << "agent " << agent.id;
    std::printf("agent %d, largest dt K_t / M_jj per joint over %d states:", agent.id, states);
    for (int j = 0; j < n; ++j) std::printf(" %.3g", largest[j]);
    std::printf("\n");
    int worst_joint = 0;
    const double worst = largest.maxCoeff(&worst_joint);
    EXPECT_LT(worst, 2.0) << "agent " << agent.id << ", joint " << worst_joint + 1;
  }
}

}  // namespace
}  // namespace tasksync
