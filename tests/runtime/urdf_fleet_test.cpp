// The shipped mixed URDF fleet (urdf-fleet-delay25: 2 PUMA 560 + 2 Panda, 3-D position tasks,
// eq. 25 under the paper's delays) converges: issue 18, item 4. Pair errors and final tracking
// errors are recomputed from timeseries.csv, not read from the summary.

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <map>

#include "run_helpers.hpp"

namespace tasksync {
namespace {

constexpr double kSettleBound = 1e-2;  // [m], the bound sync_settle_time is defined by (DESIGN.md)

TEST(UrdfFleet, SettlesUnderThePapersDelaysWithEq25) {
  test::SimRuns runs;
  runs.add("fleet", "urdf-fleet-delay25.yaml");
  const auto& run = runs["fleet"];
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

}  // namespace
}  // namespace tasksync
