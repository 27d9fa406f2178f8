// The claims of the paper's Section V.A, checked on the shipped scenarios (20 s, 1 kHz, sim).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "run_helpers.hpp"
#include "tasksync/runtime/simulator.hpp"

namespace tasksync {
namespace {

class PaperClaims : public ::testing::Test {
 protected:
  using Run = test::SimRuns::Run;

  static void SetUpTestSuite() {
    runs_ = new test::SimRuns;
    for (const char* name : {"paper-sim-nosync", "paper-sim-sync", "paper-sim-delay17", "paper-sim-delay25",
                             "paper-sim-nosubtask", "paper-sim-delay25-jitter", "paper-sim-delay25-obstacle"}) {
      runs_->add(name, std::string(name) + ".yaml");
    }
    runs_->add("arrival-order", "paper-sim-delay25-jitter.yaml",
               {"links.0.buffer={arrival_order: true}", "links.1.buffer={arrival_order: true}",
                "links.2.buffer={arrival_order: true}", "links.3.buffer={arrival_order: true}"});
  }
  static void TearDownTestSuite() { delete runs_; }
  static const Run& run(const std::string& name) { return (*runs_)[name]; }
  static double worst(const nlohmann::json& list, const char* key) {
    double out = 0.0;
    for (const auto& item : list) out = std::max(out, item[key].get<double>());
    return out;
  }

  /// Agent `id`'s joint `column` (q0, q1, ...) over t in [from, end].
  static std::vector<double> joint_after(const Run& r, int id, const std::string& column, double from) {
    std::vector<double> out;
    const auto& t = r.csv.columns.at("t");
    const auto& agent = r.csv.columns.at("agent");
    const auto& q = r.csv.columns.at(column);
    for (size_t k = 0; k < r.csv.rows(); ++k) {
      if (agent[k] == id && t[k] >= from - 1e-9) out.push_back(q[k]);
    }
    return out;
  }

 private:
  static inline test::SimRuns* runs_ = nullptr;
};

// Theorem 1 / Fig. 2: every agent tracks Xd.
TEST_F(PaperClaims, TrackingErrorConverges) {
  for (const char* name : {"paper-sim-nosync", "paper-sim-sync", "paper-sim-delay25"}) {
    for (const auto& [id, agent] : run(name).summary["agents"].items()) {
      EXPECT_LT(agent["tracking_error_final"].get<double>(), 5e-3) << name << " agent " << id;
    }
  }
}

// Theorem 1 / Fig. 2(b): with eq. 17 and no delay, every neighbour pair synchronizes.
TEST_F(PaperClaims, Eq17WithoutDelaySynchronizesEveryPair) {
  const nlohmann::json& s = run("paper-sim-sync").summary;
  for (const auto& pair : s["pairs"]) {
    EXPECT_LT(pair["sync_error_max_after_10s"].get<double>(), 1e-2) << pair.dump();
    EXPECT_LT(pair["sync_error_rms_after_5s"].get<double>(), 0.2 * pair["sync_error_rms"].get<double>());
  }
  EXPECT_FALSE(s["sync_settle_time"].is_null());
}

// Fig. 3: the sub-task keeps agent 1's first joint near 1 rad; without it the joint wanders off.
TEST_F(PaperClaims, JointCenteringSubtaskHoldsTheFirstJoint) {
  for (double q : joint_after(run("paper-sim-sync"), 1, "q0", 15.0)) EXPECT_NEAR(q, 1.0, 0.2);
  double worst = 0.0;
  for (double q : joint_after(run("paper-sim-nosubtask"), 1, "q0", 15.0)) worst = std::max(worst, std::abs(q - 1.0));
  EXPECT_GT(worst, 0.2);
}

// Fig. 4: the manipulability sub-task leaves agent 4 with a larger det(J J^T).
TEST_F(PaperClaims, ManipulabilitySubtaskRaisesDetJJt) {
  const double with = run("paper-sim-sync").summary["agents"]["4"]["det_JJt_final"];
  const double without = run("paper-sim-nosubtask").summary["agents"]["4"]["det_JJt_final"];
  EXPECT_GT(with, without);
}

// Fig. 5-7: under the time-varying delays, eq. 25 synchronizes better than eq. 17 on every pair.
TEST_F(PaperClaims, Eq25BeatsEq17UnderDelays) {
  const nlohmann::json& p17 = run("paper-sim-delay17").summary["pairs"];
  const nlohmann::json& p25 = run("paper-sim-delay25").summary["pairs"];
  ASSERT_EQ(p17.size(), p25.size());
  for (size_t k = 0; k < p17.size(); ++k) {
    ASSERT_EQ(p17[k]["a"], p25[k]["a"]);
    EXPECT_LT(p25[k]["sync_error_rms_after_5s"].get<double>(), p17[k]["sync_error_rms_after_5s"].get<double>())
        << "pair " << p17[k]["a"] << "-" << p17[k]["b"];
  }
}

// Section IV's remark on packet reordering: with jitter that reorders and 5 % loss, eq. 25 behind
// the jitter buffer stays bounded and converges, the buffer keeps dT^/dt <= 1 (never back in
// send time), while playing samples in arrival order makes T^ jump (dT^/dt far above 1, eq. 22).
TEST_F(PaperClaims, JitterBufferKeepsEq22WhereArrivalOrderBreaksIt) {
  const nlohmann::json& buffered = run("paper-sim-delay25-jitter").summary;
  for (const auto& [id, agent] : buffered["agents"].items()) {
    EXPECT_LT(agent["tracking_error_final"].get<double>(), 5e-3) << id;
  }
  EXPECT_LT(worst(buffered["pairs"], "sync_error_max_after_10s"), 5e-2);
  EXPECT_LE(worst(buffered["links"], "effective_delay_rate_max"), 1.0 + 1e-9);
  for (const auto& link : buffered["links"]) {
    EXPECT_GT(link["lost"].get<long>(), 0.03 * 20001) << link;  // the 5 % Bernoulli loss happened
    EXPECT_GT(link["reordered"].get<long>(), 0.5 * 20001) << link;  // sigma 20 ms reorders 1 ms spacing
    EXPECT_LT(link["late_dropped"].get<long>(), 0.01 * 20001) << link;
  }
  const nlohmann::json& naive = run("arrival-order").summary;
  for (const auto& link : naive["links"]) EXPECT_GT(link["effective_delay_rate_max"].get<double>(), 10.0) << link;
}

// Issue 28: agent 1's elbow (joint 2's origin) passes a sphere. Without obstacle avoidance
// (paper-sim-delay25) it comes closer than the clearance; with it (paper-sim-delay25-obstacle) it
// keeps the clearance, and every agent's tracking and every pair's sync error stay within 10 % of
// the run without it. The elbow from q_11 and l_1 alone, not from the sub-task's chain points.
TEST_F(PaperClaims, ObstacleAvoidanceKeepsTheElbowClearWithoutCostingTracking) {
  const Scenario s = load_scenario(test::scenario_path("paper-sim-delay25-obstacle.yaml"));
  const Subtask& term = s.agents[0].gains.subtasks.at(1);
  ASSERT_EQ(term.kind, Subtask::Kind::kObstacleAvoidance);
  const Obstacle& sphere = term.obstacles.at(0);
  const double l1 = s.agents[0].plant.links[0].length;
  const auto closest = [&](const Run& r) {
    double out = std::numeric_limits<double>::infinity();
    for (double q : joint_after(r, 1, "q0", 0.0)) {
      const VecX elbow = l1 * Eigen::Vector2d(std::cos(q), std::sin(q));
      out = std::min(out, (elbow - sphere.centre).norm() - sphere.radius);
    }
    return out;
  };
  const Run& without = run("paper-sim-delay25");
  const Run& with = run("paper-sim-delay25-obstacle");
  EXPECT_LT(closest(without), term.clearance);
  EXPECT_GE(closest(with), term.clearance);
  for (const auto& [id, agent] : with.summary["agents"].items()) {
    const double base = without.summary["agents"][id]["tracking_error_rms_after_5s"];
    EXPECT_LE(agent["tracking_error_rms_after_5s"].get<double>(), 1.1 * base) << "agent " << id;
  }
  ASSERT_EQ(with.summary["pairs"].size(), without.summary["pairs"].size());
  for (size_t k = 0; k < with.summary["pairs"].size(); ++k) {
    const double base = without.summary["pairs"][k]["sync_error_rms"];
    EXPECT_LE(with.summary["pairs"][k]["sync_error_rms"].get<double>(), 1.1 * base) << with.summary["pairs"][k];
  }
}

}  // namespace
}  // namespace tasksync
