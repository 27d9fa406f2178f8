// ReferenceRelay (operator.followers.share): a follower's relay of the newest leader reference
// its in-neighbours sent, against closed forms; and `sim` runs in which the followers follow a
// held operator target through the paper's delayed ring.

#include "tasksync/runtime/reference_relay.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "run_helpers.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/runtime/simulator.hpp"

namespace tasksync {
namespace {

/// The paper's path (paper-sim-base.yaml).
SinusoidTrajectory paper_path() {
  return {Eigen::Vector2d(1.2, 1.0), Eigen::Vector2d(0.5, 0.3), Eigen::Vector2d(1.0, 1.0),
          Eigen::Vector2d(0.0, M_PI / 2)};
}

/// T12(t) of the paper's ring [s].
double paper_delay(double t) { return 0.6 + 0.5 * std::sin(t / 2.0); }

TEST(ReferenceRelay, RelaysTheNewestLeaderReferenceItHears) {
  const SinusoidTrajectory path = paper_path();
  const FollowerSharing spec{true, 0.1};
  ReferenceRelay follower(spec, path, 0.001);
  EXPECT_EQ(follower.shared()[2], 0.0);  // before anything is heard: the nominal Xd
  const VecRef older = leader_reference(Eigen::Vector2d(0.1, 0.2), true, 1.0);
  const VecRef newer = leader_reference(Eigen::Vector2d(0.3, 0.4), false, 1.5);
  const VecRef silent = leader_reference(Eigen::Vector2d(9.0, 9.0), true, 2.0);
  const NeighbourReference heard[] = {{older, 1.0}, {newer, 0.5}, {silent, 0.0}};
  follower.update(heard);
  EXPECT_EQ(follower.shared(), newer);  // the newest heard; a silent link (weight 0) counts not
  const NeighbourReference stale[] = {{older, 1.0}};
  follower.update(stale);
  EXPECT_EQ(follower.shared(), newer);  // never back to an older one
}

TEST(ReferenceRelay, RelativeOffsetIsTheLeadersOnceHeard) {
  // A leader's constant offset relative to the nominal path (h = 0), heard 0.1-1.1 s late: the
  // follower's Xd is the nominal one plus that offset, once the filter has settled
  // ((1 + 10 t) e^(-10 t) < 1e-9 after 3 s).
  const SinusoidTrajectory path = paper_path();
  const FollowerSharing spec{true, 0.1};
  const double dt = 0.001;
  ReferenceRelay follower(spec, path, dt);
  const Eigen::Vector2d offset(0.2, -0.1);
  TrajectorySample desired;
  for (long k = 0; k <= 3000; ++k) {
    const double t = k * dt;
    desired = follower.desired(path.at(t));
    const NeighbourReference heard{leader_reference(offset, false, t - paper_delay(t)), 1.0};
    follower.update(std::span(&heard, 1));
  }
  const TrajectorySample nominal = path.at(3.0);
  EXPECT_LT((desired.x - nominal.x - offset).norm(), 1e-8);
  EXPECT_LT((desired.xdot - nominal.xdot).norm(), 1e-7);
}

TEST(ReferenceRelay, AnchoredOffsetMeansAPointInTheTaskFrameWhateverTheDelay) {
  // The leader held at point P: it sends o(tau) = P - Xd(tau), h = 1, delayed by the paper's T12.
  // The follower's Xd is P itself, although every reference it hears is 0.1-1.1 s old and the
  // nominal path moved on meanwhile.
  const SinusoidTrajectory path = paper_path();
  const FollowerSharing spec{true, 0.1};
  const double dt = 0.001;
  ReferenceRelay follower(spec, path, dt);
  const Eigen::Vector2d point(1.5, 0.8);
  TrajectorySample desired;
  for (long k = 0; k <= 3000; ++k) {
    const double t = k * dt;
    desired = follower.desired(path.at(t));
    const double tau = t - paper_delay(t);
    const NeighbourReference heard{leader_reference(point - path.at(tau).x, true, tau), 1.0};
    follower.update(std::span(&heard, 1));
  }
  EXPECT_LT((desired.x - point).norm(), 1e-8);
  EXPECT_LT(desired.xdot.norm(), 1e-7);
  EXPECT_LT(desired.xddot.norm(), 1e-6);
}

/// A hand-written operator.csv: hold `point` from t = 1 s.
std::string held_trace(const test::TempDir& dir, const Eigen::Vector2d& point) {
  OperatorReceipt hold;
  hold.applied = true;
  hold.active = true;
  hold.target = hold.applied_target = point;
  return dir.write("held.csv", operator_csv_header(2) + operator_csv_row(1000, 1.0, hold));
}

struct FollowerDistances {
  double rms_to_leader = 0.0;  ///< RMS |X_i - X_leader| after `settled` [m]
  double xd_to_point = 0.0;    ///< |Xd_i - point| at the last row [m]
};

/// `sim` of operator-target.yaml (eq. 25 under the paper's delays) with the leader held at
/// `point` from 1 s, for 8 s; per follower id, distances after 5 s.
std::map<int, FollowerDistances> held_run(const test::TempDir& dir, const Eigen::Vector2d& point, bool share) {
  const std::string name = share ? "shared" : "alone";
  const Scenario s = load_scenario(test::scenario_path("operator-target.yaml"),
                                   {"operator.trace=" + held_trace(dir, point), "duration=8.0",
                                    std::string("operator.followers.share=") + (share ? "true" : "false")});
  const SimulationResult result = run_simulation(s, dir.path() / name);
  EXPECT_TRUE(result.ok) << result.error;
  const test::Csv csv = test::read_csv(dir.path() / name / "timeseries.csv");
  const auto& col = csv.columns;
  std::map<double, Eigen::Vector2d> leader;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    if (col.at("agent")[r] == 1) leader[col.at("t")[r]] = {col.at("x0")[r], col.at("x1")[r]};
  }
  std::map<int, FollowerDistances> out;
  std::map<int, int> count;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    const int id = static_cast<int>(col.at("agent")[r]);
    if (id == 1) continue;
    const Eigen::Vector2d x(col.at("x0")[r], col.at("x1")[r]);
    if (col.at("t")[r] >= 5.0) {
      out[id].rms_to_leader += (x - leader.at(col.at("t")[r])).squaredNorm();
      ++count[id];
    }
    out[id].xd_to_point = (Eigen::Vector2d(col.at("xd0")[r], col.at("xd1")[r]) - point).norm();
  }
  for (auto& [id, d] : out) d.rms_to_leader = std::sqrt(d.rms_to_leader / count[id]);
  return out;
}

TEST(OperatorFollowers, HeldTargetIsFollowedByEveryFollowerThroughTheDelayedRing) {
  test::TempDir dir;
  const Eigen::Vector2d point(1.5, 0.8);
  const auto shared = held_run(dir, point, true);
  const auto alone = held_run(dir, point, false);
  ASSERT_EQ(shared.size(), 3u);
  for (const auto& [id, d] : shared) {
    // Every follower's Xd is the held point (relayed under the ring's 0.1-1.1 s delays, agent 3
    // two hops away), and each arm is there with the leader.
    EXPECT_LT(d.xd_to_point, 1e-3) << "agent " << id;
    EXPECT_LT(d.rms_to_leader, 0.05) << "agent " << id;
    // Without sharing the follower's Xd stays the nominal one: at t = 8 s, 0.25 m from the point.
    EXPECT_GT(alone.at(id).xd_to_point, 0.1) << "agent " << id;
    EXPECT_LT(d.rms_to_leader, 0.2 * alone.at(id).rms_to_leader) << "agent " << id;
  }
}

}  // namespace
}  // namespace tasksync
