// OperatorInput: the operator's commands through the link model, the checks, and the reference
// filter, against hand computations; and `sim` runs with an operator trace.

#include "tasksync/runtime/operator_input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "run_helpers.hpp"
#include "tasksync/runtime/config_node.hpp"
#include "tasksync/runtime/scenario.hpp"
#include "tasksync/runtime/simulator.hpp"

namespace tasksync {
namespace {

constexpr double kDt = 0.001;

OperatorSpec box_spec() {
  OperatorSpec spec;
  spec.agent = 0;
  spec.speed = 0.5;
  spec.workspace_min = Eigen::Vector2d(0.9, 0.6);
  spec.workspace_max = Eigen::Vector2d(1.6, 1.3);
  spec.smoothing = 0.1;
  spec.release = 0.5;
  return spec;
}

TrajectorySample still_nominal() {
  return {Eigen::Vector2d(1.2, 1.0), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
}

OperatorCommand command(long seq, double t, bool active, Eigen::Vector2d target) {
  return {seq, t, 0, active, target};
}

TEST(OperatorInput, WithoutCommandsXdIsTheNominalOne) {
  const OperatorSpec spec = box_spec();
  OperatorInput input(spec, kDt);
  const SinusoidTrajectory traj{Eigen::Vector2d(1.2, 1.0), Eigen::Vector2d(0.5, 0.3), Eigen::Vector2d(1, 1),
                                Eigen::Vector2d(0, 1.5707963267948966)};
  OperatorReceipt receipt;
  for (long k = 0; k < 2000; ++k) {
    const TrajectorySample nominal = traj.at(k * kDt);
    const TrajectorySample xd = input.desired(k, nominal, receipt);
    ASSERT_EQ(xd.x, nominal.x);
    ASSERT_EQ(xd.xdot, nominal.xdot);
    ASSERT_EQ(xd.xddot, nominal.xddot);
    ASSERT_FALSE(receipt.applied);
  }
}

TEST(OperatorInput, LinkDelaysEachCommandByItsModel) {
  OperatorSpec spec = box_spec();
  spec.link.delay = netem::DelayModel(0.05, {});
  OperatorInput input(spec, kDt);
  input.file(command(0, 0.1, true, Eigen::Vector2d(1.3, 1.0)));
  OperatorReceipt receipt;
  long applied_at = -1;
  for (long k = 0; k < 400; ++k) {
    input.desired(k, still_nominal(), receipt);
    if (receipt.applied) applied_at = k;
  }
  // Sent at 0.1 s over a constant 0.05 s: due at 0.15 s, step 150.
  EXPECT_EQ(applied_at, 150);
  EXPECT_EQ(input.counts().applied, 1);
}

TEST(OperatorInput, ClampsRateLimitsAndDropsAsCounted) {
  const OperatorSpec spec = box_spec();
  OperatorInput input(spec, kDt);
  OperatorReceipt receipt;
  const TrajectorySample nominal = still_nominal();
  // Step 0: three commands at once: the newest applies, two floods. Its target lies outside the
  // box on x and is clamped; it jumps 0.7 m from Xd in one step: rate-limited.
  input.file(command(0, 0.0, true, Eigen::Vector2d(1.25, 1.0)));
  input.file(command(1, 0.0, true, Eigen::Vector2d(1.3, 1.0)));
  input.file(command(2, 0.0, true, Eigen::Vector2d(2.5, 0.7)));
  input.desired(0, nominal, receipt);
  ASSERT_TRUE(receipt.applied);
  EXPECT_EQ(receipt.seq, 2);
  EXPECT_TRUE(receipt.clamped);
  EXPECT_EQ(receipt.applied_target, Eigen::Vector2d(1.6, 0.7));
  EXPECT_TRUE(receipt.rate_limited);
  // Step 1: NaN dropped. Step 10: a move of 0.004 m over 10 ms = 0.4 m/s, within 0.5 m/s.
  input.file(command(3, 0.001, true, Eigen::Vector2d(std::nan(""), 1.0)));
  input.desired(1, nominal, receipt);
  EXPECT_FALSE(receipt.applied);
  for (long k = 2; k < 10; ++k) input.desired(k, nominal, receipt);
  input.file(command(4, 0.01, true, Eigen::Vector2d(1.6, 0.704)));
  input.desired(10, nominal, receipt);
  ASSERT_TRUE(receipt.applied);
  EXPECT_FALSE(receipt.clamped);
  EXPECT_FALSE(receipt.rate_limited);
  // Step 11: 0.001 m in 1 ms = 1 m/s: rate-limited.
  input.file(command(5, 0.011, true, Eigen::Vector2d(1.6, 0.705)));
  input.desired(11, nominal, receipt);
  EXPECT_TRUE(receipt.rate_limited);
  const OperatorCounts& c = input.counts();
  EXPECT_EQ(c.received, 6);
  EXPECT_EQ(c.flood, 2);
  EXPECT_EQ(c.nonfinite, 1);
  EXPECT_EQ(c.applied, 3);
  EXPECT_EQ(c.clamped, 1);
  EXPECT_EQ(c.rate_limited, 2);
}

TEST(OperatorInput, RateLimitDropsCommandsCloserThanItsPeriod) {
  OperatorSpec spec = box_spec();
  spec.rate = 100.0;  // one per 10 ms
  OperatorInput input(spec, kDt);
  OperatorReceipt receipt;
  long applied = 0;
  // One command every step for 100 steps: every tenth is taken.
  for (long k = 0; k < 100; ++k) {
    input.file(command(k, k * kDt, true, Eigen::Vector2d(1.2, 1.0)));
    input.desired(k, still_nominal(), receipt);
    applied += receipt.applied;
  }
  EXPECT_EQ(applied, 10);
  EXPECT_EQ(input.counts().flood, 90);
}

TEST(OperatorInput, HeldTargetIsReachedWithinTheSpeedLimit) {
  const OperatorSpec spec = box_spec();
  OperatorInput input(spec, kDt);
  OperatorReceipt receipt;
  const Eigen::Vector2d target(1.5, 0.7);
  input.file(command(0, 0.0, true, target));
  double fastest = 0.0;
  TrajectorySample xd;
  for (long k = 0; k < 5000; ++k) {
    xd = input.desired(k, still_nominal(), receipt);
    fastest = std::max(fastest, xd.xdot.norm());
  }
  EXPECT_LE(fastest, spec.speed * (1 + 1e-9));
  EXPECT_LT((xd.x - target).norm(), 1e-9);
  EXPECT_LT(xd.xdot.norm(), 1e-9);
}

TEST(OperatorInput, ReleaseReturnsToTheNominalXdContinuously) {
  const OperatorSpec spec = box_spec();
  OperatorInput input(spec, kDt);
  const SinusoidTrajectory traj{Eigen::Vector2d(1.2, 1.0), Eigen::Vector2d(0.2, 0.1), Eigen::Vector2d(1, 1),
                                Eigen::Vector2d(0, 1.5707963267948966)};
  OperatorReceipt receipt;
  input.file(command(0, 0.0, true, Eigen::Vector2d(1.5, 0.7)));
  input.file(command(1, 2.0, false, Eigen::Vector2d(1.5, 0.7)));
  TrajectorySample previous = input.desired(0, traj.at(0), receipt);
  double largest_xd_jump = 0.0, largest_xdot_jump = 0.0, largest_xdot = 0.0;
  double largest_xddot = previous.xddot.norm();
  long returned_at = -1;
  for (long k = 1; k < 20000; ++k) {
    const TrajectorySample nominal = traj.at(k * kDt);
    const TrajectorySample xd = input.desired(k, nominal, receipt);
    largest_xd_jump = std::max(largest_xd_jump, (xd.x - previous.x).norm());
    largest_xdot_jump = std::max(largest_xdot_jump, (xd.xdot - previous.xdot).norm());
    largest_xdot = std::max(largest_xdot, xd.xdot.norm());
    largest_xddot = std::max(largest_xddot, xd.xddot.norm());
    if (returned_at < 0 && k > 2000 && xd.x == nominal.x) returned_at = k;
    previous = xd;
  }
  // Continuous: each step moves Xd by about |Xd'| dt and Xd' by |Xd''| dt (within the
  // integration's O(dt^2)), also where the operator lets go and where Xd rejoins the nominal one;
  // and both stay bounded.
  EXPECT_LE(largest_xd_jump, largest_xdot * kDt * 1.01);
  EXPECT_LE(largest_xdot_jump, largest_xddot * kDt * 1.01);
  EXPECT_LT(largest_xdot, 1.0);
  EXPECT_LT(largest_xddot, 20.0);
  // Back on the nominal Xd, exactly, within 25 release time constants of letting go: (1 + x) e^-x
  // of a 0.4 m offset falls below the 1e-9 tolerance at x = 23.4.
  ASSERT_GT(returned_at, 2000);
  EXPECT_LT((returned_at - 2000) * kDt, 25 * spec.release);
}

TEST(OperatorTrace, RowsReadBackAsWritten) {
  OperatorReceipt r;
  r.applied = true;
  r.seq = 7;
  r.active = true;
  r.send_time = 0.1 + 1e-17;
  r.wall_send_ns = 1234567890123;
  r.target = Eigen::Vector2d(1.0 / 3.0, std::nan(""));
  r.applied_target = Eigen::Vector2d(1.0 / 3.0, 0.6);
  test::TempDir dir;
  const std::string file =
      dir.write("operator.csv", operator_csv_header(2) + operator_csv_row(42, 0.042, r) + operator_csv_row(43, 0.043, r));
  const std::vector<OperatorTraceRow> rows = read_operator_trace(file, 2);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].step, 42);
  EXPECT_EQ(rows[0].command.seq, 7);
  EXPECT_EQ(rows[0].command.target[0], 1.0 / 3.0);
  EXPECT_TRUE(std::isnan(rows[0].command.target[1]));
  EXPECT_EQ(rows[0].command.send_time, r.send_time);
  EXPECT_EQ(rows[0].command.wall_send_ns, r.wall_send_ns);
  EXPECT_THROW(read_operator_trace(dir.write("bad.csv", operator_csv_header(3)), 2), std::runtime_error);
}

TEST(OperatorScenario, ValidationNamesTheKey) {
  const std::string base = test::scenario_path("operator-target.yaml");
  const auto message = [&](const std::string& set) {
    try {
      load_scenario(base, {set});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("operator.agent=9").find("no agent has id 9"), std::string::npos);
  EXPECT_NE(message("operator.mode=joystick").find("operator.mode"), std::string::npos);
  EXPECT_NE(message("operator.limits.speed=-1").find("operator.limits.speed"), std::string::npos);
  EXPECT_NE(message("operator.limits.rate=5000").find("operator.limits.rate"), std::string::npos);
  EXPECT_NE(message("operator.limits.workspace.max=[0.5, 1.3]").find("max > min"), std::string::npos);
  // (2.5, 1.3) is beyond agent 3's 2.1 m reach.
  EXPECT_NE(message("operator.limits.workspace.max=[2.5, 1.3]").find("out of reach of agent"), std::string::npos);
  EXPECT_NE(message("operator.release=0.001").find("time constant"), std::string::npos);
  EXPECT_NE(message("operator.trace=missing.csv").find("operator.trace"), std::string::npos);
  EXPECT_NE(message("operator.link.delay.offset=-1").find("operator.link"), std::string::npos);
  EXPECT_EQ(message("operator.release=0.3"), "accepted");
  // operator.followers (ReferenceRelay).
  EXPECT_NE(message("operator.followers.smoothing=0.001").find("operator.followers.smoothing"), std::string::npos);
  EXPECT_NE(message("operator.followers.share=perhaps").find("operator.followers.share"), std::string::npos);
  EXPECT_NE(message("operator.followers.gain=5").find("gain"), std::string::npos);  // no such key
  EXPECT_EQ(message("operator.followers.smoothing=0.3"), "accepted");
  EXPECT_TRUE(load_scenario(base).operator_spec.shares_reference());
}

/// A hand-written operator.csv: hold (1.5, 0.8) from t = 1 s, let go at t = 6 s.
std::string held_trace(const test::TempDir& dir) {
  OperatorReceipt hold;
  hold.applied = true;
  hold.active = true;
  hold.target = hold.applied_target = Eigen::Vector2d(1.5, 0.8);
  OperatorReceipt release = hold;
  release.seq = 1;
  release.active = false;
  return dir.write("held.csv", operator_csv_header(2) + operator_csv_row(1000, 1.0, hold) +
                                   operator_csv_row(6000, 6.0, release));
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// `sim` of operator-target.yaml (eq. 25 under the paper's delays) replaying `trace`.
nlohmann::json simulate(const std::string& trace, const std::filesystem::path& out,
                        std::vector<std::string> overrides = {}) {
  overrides.push_back("operator.trace=" + trace);
  const Scenario s = load_scenario(test::scenario_path("operator-target.yaml"), overrides);
  const SimulationResult result = run_simulation(s, out);
  EXPECT_TRUE(result.ok) << result.error;
  return result.summary;
}

/// The rows of agent `id` in timeseries.csv.
std::vector<std::size_t> rows_of(const test::Csv& csv, int id) {
  std::vector<std::size_t> rows;
  for (std::size_t r = 0; r < csv.rows(); ++r) {
    if (csv.columns.at("agent")[r] == id) rows.push_back(r);
  }
  return rows;
}

TEST(OperatorSim, LeaderTracksTheHeldTarget) {
  test::TempDir dir;
  const std::string trace = held_trace(dir);
  const nlohmann::json summary = simulate(trace, dir.path() / "eq25", {"duration=5.5"});
  const test::Csv eq25 = test::read_csv(dir.path() / "eq25" / "timeseries.csv");
  const std::size_t last = rows_of(eq25, 1).back();
  // Xd reached the target (the filter settles within 5 s), and the leader follows its Xd with the
  // controller's convergence.
  EXPECT_NEAR(eq25.columns.at("xd0")[last], 1.5, 1e-6);
  EXPECT_NEAR(eq25.columns.at("xd1")[last], 0.8, 1e-6);
  EXPECT_LT(summary["agents"]["1"]["tracking_error_final"].get<double>(), 0.02);
  EXPECT_EQ(summary["operator"]["applied"], 1);  // the release at 6 s lies beyond the run
  EXPECT_EQ(summary["operator"]["replayed"], true);
}

TEST(OperatorSim, ReplayOfARecordingIsBitForBit) {
  test::TempDir dir;
  simulate(held_trace(dir), dir.path() / "first", {"duration=12.0"});
  const std::filesystem::path recorded = dir.path() / "first" / "operator.csv";
  simulate(recorded.string(), dir.path() / "replay", {"duration=12.0"});
  const std::string first = read_file(dir.path() / "first" / "timeseries.csv");
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, read_file(dir.path() / "replay" / "timeseries.csv"));
  EXPECT_EQ(read_file(recorded), read_file(dir.path() / "replay" / "operator.csv"));
  // The leader's Xd left the nominal path and came back to it.
  const test::Csv csv = test::read_csv(dir.path() / "first" / "timeseries.csv");
  const Scenario s = load_scenario(test::scenario_path("operator-target.yaml"));
  double largest_offset = 0.0, final_offset = 0.0;
  for (const std::size_t r : rows_of(csv, 1)) {
    const VecX nominal = s.trajectory.at(csv.columns.at("t")[r]).x;
    final_offset = std::hypot(csv.columns.at("xd0")[r] - nominal[0], csv.columns.at("xd1")[r] - nominal[1]);
    largest_offset = std::max(largest_offset, final_offset);
  }
  EXPECT_GT(largest_offset, 0.1);
  EXPECT_LT(final_offset, 1e-3);  // 6 s = 12 release time constants after letting go
}

}  // namespace
}  // namespace tasksync
