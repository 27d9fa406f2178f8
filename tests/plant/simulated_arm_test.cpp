// SimulatedArm's hardware effects against closed-form motions of one link without gravity
// (inertia about the joint J = m l^2 / 4 + I), and the Omni's mechanical stops.

#include "tasksync/plant/simulated_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eigen_compare.hpp"
#include "tasksync/plant/omni.hpp"
#include "tasksync/plant/planar_arm.hpp"

namespace tasksync {
namespace {

constexpr double kDt = 1e-3;

const PlanarArmModel& one_link() {
  static const PlanarArmModel arm({{1.0, 2.0, 0.1}}, 0.0);  // J = 2 * 0.25 + 0.1 = 0.6
  return arm;
}
constexpr double kJ = 0.6;

ArmState state1(double q, double qdot) {
  ArmState s{VecQ(1), VecQ(1)};
  s.q << q;
  s.qdot << qdot;
  return s;
}

VecQ torque1(double u) { return VecQ::Constant(1, u); }

void run(SimulatedArm& arm, const VecQ& u, double seconds) {
  for (long k = 0; k < std::lround(seconds / kDt); ++k) {
    arm.command(u);
    arm.tick(kDt);
  }
}

TEST(SimulatedArm, IdealDeviceSensesTheExactStateOfTheRk4Plant) {
  SimulatedArm device(one_link(), state1(0.2, 1.0), 1);
  ArmPlant plant(one_link());
  ArmState reference = state1(0.2, 1.0);
  for (int k = 0; k < 100; ++k) {
    device.command(torque1(0.3));
    device.tick(kDt);
    plant.advance(reference, torque1(0.3), kDt);
  }
  EXPECT_EQ(device.sensed().q, reference.q);
  EXPECT_EQ(device.sensed().qdot, reference.qdot);
}

TEST(SimulatedArm, ViscousFrictionDecaysExponentially) {
  DeviceEffects effects;
  effects.friction.viscous = VecQ::Constant(1, 0.3);
  SimulatedArm arm(one_link(), state1(0.0, 2.0), 1, effects);
  run(arm, torque1(0.0), 1.0);
  EXPECT_NEAR(arm.true_state().qdot[0], 2.0 * std::exp(-0.3 / kJ * 1.0), 1e-9);
}

TEST(SimulatedArm, CoulombFrictionDeceleratesAtFOverJThenHolds) {
  DeviceEffects effects;
  effects.friction.coulomb = VecQ::Constant(1, 0.3);
  SimulatedArm arm(one_link(), state1(0.0, 1.0), 1, effects);
  run(arm, torque1(0.0), 1.0);
  EXPECT_NEAR(arm.true_state().qdot[0], 1.0 - 0.3 / kJ * 1.0, 1e-4);
  run(arm, torque1(0.0), 2.0);  // stopped at t = 2 s; stays (within the smoothing width)
  EXPECT_LT(std::abs(arm.true_state().qdot[0]), effects.friction.coulomb_velocity);
  // Travelled 1^2 / (2 * 0.5) = 1 rad.
  EXPECT_NEAR(arm.true_state().q[0], 1.0, 5e-3);
}

TEST(SimulatedArm, SaturatesTheCommandedTorque) {
  DeviceEffects effects;
  effects.torque_limit = VecQ::Constant(1, 0.5);
  SimulatedArm arm(one_link(), state1(0.0, 0.0), 1, effects);
  run(arm, torque1(-5.0), 1.0);
  EXPECT_EQ(arm.applied_torque()[0], -0.5);
  EXPECT_NEAR(arm.true_state().qdot[0], -0.5 / kJ, 1e-9);
}

TEST(SimulatedArm, QuantizesAnglesToTheEncoderResolution) {
  DeviceEffects effects;
  effects.encoder_resolution = 1e-3;
  SimulatedArm arm(one_link(), state1(0.12345, 0.7), 1, effects);
  for (int k = 0; k < 200; ++k) {
    arm.command(torque1(0.0));
    arm.tick(kDt);
    const double counts = arm.sensed().q[0] / effects.encoder_resolution;
    EXPECT_NEAR(counts, std::round(counts), 1e-9);
    EXPECT_LE(std::abs(arm.sensed().q[0] - arm.true_state().q[0]), 0.5 * effects.encoder_resolution + 1e-15);
  }
}

TEST(SimulatedArm, FilteredDifferenceRecoversAConstantRate) {
  DeviceEffects effects;
  effects.encoder_resolution = 1e-3;
  effects.velocity_cutoff_hz = 50.0;
  SimulatedArm arm(one_link(), state1(0.0, 1.3), 1, effects);
  EXPECT_EQ(arm.sensed().qdot[0], 1.3);  // placed at that rate
  run(arm, torque1(0.0), 0.2);
  double sum = 0.0;
  for (int k = 0; k < 100; ++k) {
    run(arm, torque1(0.0), kDt);
    sum += arm.sensed().qdot[0];
  }
  EXPECT_NEAR(sum / 100, 1.3, 0.01);
  // A step in rate shows with the filter's lag: after one time constant 1 - 1/e of the step.
  SimulatedArm step(one_link(), state1(0.0, 0.0), 1, DeviceEffects{{}, {}, 0.0, 50.0});
  step.command(torque1(kJ * 1.0 / kDt));  // +1 rad/s within the first period
  step.tick(kDt);
  run(step, torque1(0.0), 1.0 / (2 * M_PI * 50.0) - kDt);
  EXPECT_NEAR(step.sensed().qdot[0], 1.0 - std::exp(-1.0), 0.1);
}

TEST(SimulatedArm, StopsAtTheOmnisJointLimits) {
  const OmniModel omni;
  const JointLimits limits = omni.joint_limits();
  ArmState start{VecQ(3), VecQ::Zero(3)};
  start.q << 0.0, limits.upper[1] - 0.05, 0.0;
  SimulatedArm arm(omni, start, 1);
  VecQ u(3);
  u << 0.0, 0.5, 0.0;  // drives the shoulder up into its stop
  run(arm, u, 0.5);
  EXPECT_EQ(arm.true_state().q[1], limits.upper[1]);
  EXPECT_LE(arm.true_state().qdot[1], 0.0);
  EXPECT_TRUE(limits.contains(arm.true_state().q));
}

TEST(SimulatedArm, RejectsBadEffects) {
  DeviceEffects effects;
  effects.torque_limit = VecQ::Constant(1, 0.0);
  EXPECT_THROW(SimulatedArm(one_link(), state1(0, 0), 1, effects), std::invalid_argument);
  effects = {};
  effects.friction.viscous = VecQ::Constant(2, 0.1);
  EXPECT_THROW(SimulatedArm(one_link(), state1(0, 0), 1, effects), std::invalid_argument);
}

// Sizes are checked once, here: the model's per-call functions only assert them.
TEST(SimulatedArm, RejectsAnInitialStateOfTheWrongSize) {
  try {
    SimulatedArm(one_link(), ArmState{VecQ::Zero(1), VecQ::Zero(2)}, 1);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "simulated arm: initial qdot: expected 1 entries, got 2");
  }
}

}  // namespace
}  // namespace tasksync
