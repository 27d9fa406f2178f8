// OperatorInput: the operator's commands through the link model, the checks, and the reference
// filter, against hand computations; and `sim` runs with an operator trace.

#include "tasksync/runtime/operator_input.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>

#include "run_helpers.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/plant_spec.hpp"
#include "tasksync/scenario/scenario.hpp"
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

/// What loading `scenario` with `--set set` says: the ConfigError's message, or "accepted".
std::string load_verdict(const std::string& scenario, const std::string& set) {
  try {
    load_scenario(scenario, {set});
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(OperatorScenario, ValidationNamesTheKey) {
  const std::string base = test::scenario_path("operator-target.yaml");
  const auto message = [&](const std::string& set) { return load_verdict(base, set); };
  EXPECT_NE(message("operator.agent=9").find("no agent has id 9"), std::string::npos);
  EXPECT_NE(message("operator.mode=joystick").find("operator.mode"), std::string::npos);
  EXPECT_NE(message("operator.force.stiffness=50").find("only with mode: force"), std::string::npos);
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

// Force mode's keys: each bad one names itself (the CLI exits 2 on a ConfigError).
TEST(OperatorScenario, ForceKeysAreValidated) {
  const std::string base = test::scenario_path("operator-force.yaml");
  const auto message = [&](const std::string& set) { return load_verdict(base, set); };
  EXPECT_NE(message("operator.force.stiffness=0").find("operator.force.stiffness"), std::string::npos);
  EXPECT_NE(message("operator.force.stiffness=.nan").find("operator.force.stiffness"), std::string::npos);
  EXPECT_NE(message("operator.force.damping=-1").find("operator.force.damping"), std::string::npos);
  EXPECT_NE(message("operator.force.max=-2").find("operator.force.max"), std::string::npos);
  EXPECT_NE(message("operator.force.spring=3").find("spring"), std::string::npos);
  EXPECT_EQ(message("operator.force.damping=0"), "accepted");
  const Scenario s = load_scenario(base);
  EXPECT_EQ(s.operator_spec.mode, OperatorMode::kForce);
  EXPECT_EQ(s.operator_spec.force.stiffness, 50.0);
  // Defaults: a force block may leave any key out.
  const std::string target = test::scenario_path("operator-target.yaml");
  const Scenario defaults = load_scenario(target, {"operator.mode=force", "operator.followers.share=false"});
  EXPECT_EQ(defaults.operator_spec.force.max, OperatorForce{}.max);
  // A force-mode leader keeps its nominal Xd: there is no operator reference for the followers.
  EXPECT_NE(load_verdict(target, "operator.mode=force").find("operator.followers.share"), std::string::npos);
}

// Force mode: Xd stays nominal; the pointer p starts at Xd and moves to the held target at
// `speed`; F = K (p - X) + D (p' - X'), at most `max`; zero once let go.
TEST(OperatorInput, ForceIsASpringDamperFromThePointerAndZeroOnceLetGo) {
  OperatorSpec spec = box_spec();
  spec.mode = OperatorMode::kForce;
  spec.force = {50.0, 10.0, 20.0};
  OperatorInput input(spec, kDt);
  const TrajectorySample nominal = still_nominal();  // (1.2, 1.0), still
  const Eigen::Vector2d at_rest = Eigen::Vector2d::Zero();
  input.file(command(0, 0.0, true, Eigen::Vector2d(1.5, 1.0)));
  OperatorReceipt receipt;
  TrajectorySample xd = input.desired(0, nominal, receipt);
  EXPECT_TRUE(receipt.applied);
  EXPECT_EQ(xd.x, nominal.x);
  // One step at 0.5 m/s: p = Xd + (0.0005, 0); p' = (0.5, 0).
  Eigen::Vector2d f = input.force(nominal.x, at_rest);
  EXPECT_NEAR(f[0], 50.0 * 0.0005 + 10.0 * 0.5, 1e-9);
  EXPECT_NEAR(f[1], 0.0, 1e-12);
  for (long k = 1; k < 1000; ++k) xd = input.desired(k, nominal, receipt);  // 0.3 m takes 0.6 s
  EXPECT_EQ(xd.x, nominal.x);
  EXPECT_EQ(xd.xdot, nominal.xdot);
  f = input.force(nominal.x, at_rest);
  EXPECT_NEAR(f[0], 50.0 * 0.3, 1e-9);  // p at the target, still
  f = input.force(Eigen::Vector2d(1.5, 1.0), Eigen::Vector2d(0.1, -0.2));
  EXPECT_NEAR(f[0], -1.0, 1e-9);  // the damper alone
  EXPECT_NEAR(f[1], 2.0, 1e-9);
  f = input.force(Eigen::Vector2d(0.9, 0.6), at_rest);  // 50 * 0.75 m = 37.5 N: clamped, same direction
  EXPECT_NEAR(f.norm(), 20.0, 1e-9);
  EXPECT_NEAR(f[1] / f[0], 0.4 / 0.6, 1e-9);
  input.file(command(1, 1.0, false, Eigen::Vector2d::Zero()));
  xd = input.desired(1000, nominal, receipt);
  EXPECT_TRUE(receipt.applied);
  EXPECT_EQ(xd.x, nominal.x);
  EXPECT_EQ(input.force(Eigen::Vector2d(0.9, 0.6), Eigen::Vector2d(1.0, 1.0)), Eigen::Vector2d::Zero());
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

/// operator-force.yaml with a still Xd = (1.2, 1.0), agent 2 (two links: J invertible) as the
/// leader, no sync and exact, fixed parameters: then at rest the leader is at a static balance
/// of its controller (eq. 8) against the spring. Adaptation is off (Gamma^-1 = 1e-12) because
/// eq. 9 integrates s, which is not zero at the balance: it would slowly absorb the force into
/// the gravity estimates.
std::vector<std::string> force_balance_overrides(const std::string& trace, double duration) {
  return {"operator.agent=2", "sync.law=none", "trajectory.amplitude=[0, 0]",
          "controller.gamma_inv.inertial=1e-12", "controller.gamma_inv.gravity=1e-12",
          "controller.theta_hat0_scale=1.0", "operator.trace=" + trace,
          "duration=" + std::to_string(duration)};
}

// The held pointer p = (1.5, 0.8) pulls the leader off its Xd to where eq. 8's restoring force
// balances the spring. At rest (q' = 0, v and a constant) Y Theta = g, s = -v = J^-1 Lambda X~, so
// eq. 8 plus tau_ext = J^T F gives (K_t Lambda (J J^T)^-1 + K_J) X~ = K_f (p - X), with J at the
// balance: computed here from the model at the final q, not by the simulator. Once let go, F = 0
// and the controller pulls the leader back to Xd.
TEST(OperatorSim, ForceModeDeflectsTheLeaderToTheStaticBalance) {
  test::TempDir dir;
  const std::string trace = held_trace(dir);  // hold (1.5, 0.8) from t = 1 s, let go at t = 6 s
  const std::string scenario = test::scenario_path("operator-force.yaml");
  const Scenario held = load_scenario(scenario, force_balance_overrides(trace, 5.9));
  ASSERT_TRUE(run_simulation(held, dir.path() / "held").ok);
  const test::Csv csv = test::read_csv(dir.path() / "held" / "timeseries.csv");
  const std::size_t last = rows_of(csv, 2).back();
  const Eigen::Vector2d xd(1.2, 1.0), p(1.5, 0.8);
  const Eigen::Vector2d x(csv.columns.at("x0")[last], csv.columns.at("x1")[last]);
  EXPECT_EQ(csv.columns.at("xd0")[last], xd[0]);  // Xd stays nominal
  EXPECT_EQ(csv.columns.at("xd1")[last], xd[1]);
  const AgentSpec& leader = held.agents[1];
  const std::unique_ptr<ArmModel> model = make_model(leader.plant);
  const MatXQ j = model->jacobian(Eigen::Vector2d(csv.columns.at("q0")[last], csv.columns.at("q1")[last]));
  const double kt = leader.gains.kt[0], lambda = leader.gains.lambda[0], kj = leader.gains.kj[0];
  const double kf = held.operator_spec.force.stiffness;
  const Eigen::Matrix2d controller = kt * lambda * (j * j.transpose()).inverse() + kj * Eigen::Matrix2d::Identity();
  // The balance solved for X with this J: (K_c + K_f) X = K_c Xd + K_f p.
  const Eigen::Matrix2d pulled = controller + kf * Eigen::Matrix2d::Identity();
  const Eigen::Vector2d balance = pulled.partialPivLu().solve(controller * xd + kf * p);
  const double deflection = (balance - xd).norm();
  EXPECT_GT(deflection, 0.05);  // the spring moves the leader visibly ...
  EXPECT_LT(deflection, (p - xd).norm());  // ... but not to the pointer
  EXPECT_LT(kf * (p - balance).norm(), held.operator_spec.force.max);  // the spring, unclamped
  // 4.3 s after p reached the target (0.72 s at 0.5 m/s), 40 times the slowest closed-loop
  // time constant 1/Lambda: 1 % of the deflection covers what is left of the transient.
  EXPECT_LT((x - balance).norm(), 0.01 * deflection) << "x " << x.transpose() << " balance " << balance.transpose();

  const Scenario released = load_scenario(scenario, force_balance_overrides(trace, 9.0));
  ASSERT_TRUE(run_simulation(released, dir.path() / "released").ok);
  const test::Csv after = test::read_csv(dir.path() / "released" / "timeseries.csv");
  const std::size_t end = rows_of(after, 2).back();
  EXPECT_LT(std::hypot(after.columns.at("x0")[end] - xd[0], after.columns.at("x1")[end] - xd[1]), 1e-3);
}

// A recorded force-mode run replays bit for bit: the force is recomputed from the recorded
// commands and the (deterministic) state.
TEST(OperatorSim, ForceModeReplayIsBitForBit) {
  test::TempDir dir;
  const std::string scenario = test::scenario_path("operator-force.yaml");
  const auto simulate_force = [&](const std::string& trace, const std::string& out) {
    const Scenario s = load_scenario(scenario, {"operator.trace=" + trace, "duration=9.0"});
    const SimulationResult result = run_simulation(s, dir.path() / out);
    EXPECT_TRUE(result.ok) << result.error;
  };
  simulate_force(held_trace(dir), "first");
  const std::filesystem::path recorded = dir.path() / "first" / "operator.csv";
  simulate_force(recorded.string(), "replay");
  const std::string first = read_file(dir.path() / "first" / "timeseries.csv");
  EXPECT_FALSE(first.empty());
  EXPECT_EQ(first, read_file(dir.path() / "replay" / "timeseries.csv"));
  EXPECT_EQ(read_file(recorded), read_file(dir.path() / "replay" / "operator.csv"));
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
