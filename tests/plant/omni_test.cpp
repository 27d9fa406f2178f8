// OmniModel: closed-form kinematics against KDL's chain and finite differences, the ground-truth
// dynamics against hand-computed torques, inverse kinematics and the workspace.

#include "tasksync/plant/omni.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "eigen_compare.hpp"
#include "tasksync/plant/kdl_reference.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

constexpr double kFdStep = 1e-6;
constexpr int kSamples = 50;

/// A random configuration inside the Omni's joint ranges.
VecQ random_configuration(const OmniModel& omni, test::RandomStates& random) {
  const JointLimits limits = omni.joint_limits();
  VecQ q(3);
  for (int j = 0; j < 3; ++j) q[j] = random.scalar(limits.lower[j], limits.upper[j]);
  return q;
}

TEST(OmniModel, KinematicsMatchKdlChain) {
  const OmniModel omni;
  KdlReference kdl(omni.parameters());
  test::RandomStates random(31);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(3, M_PI);
    EXPECT_TRUE(matrices_near(omni.forward_kinematics(q), kdl.tip_position(q), 1e-14));
    EXPECT_TRUE(matrices_near(omni.jacobian(q), kdl.tip_jacobian(q), 1e-14));
  }
}

TEST(OmniModel, HomePoseIsUpperArmUpLowerArmLevel) {
  const OmniModel omni;
  const double l1 = omni.parameters().l1, l2 = omni.parameters().l2;
  VecQ home(3);
  home << 0.0, M_PI / 2, 0.0;
  EXPECT_TRUE(matrices_near(omni.forward_kinematics(home), Eigen::Vector3d(0.0, l1, l2), 1e-15));
  // Yawing by +90 degrees about +y turns the heading +z into +x.
  home[0] = M_PI / 2;
  EXPECT_TRUE(matrices_near(omni.forward_kinematics(home), Eigen::Vector3d(l2, l1, 0.0), 1e-15));
}

TEST(OmniModel, JacobianAndItsRateMatchFiniteDifferences) {
  const OmniModel omni;
  test::RandomStates random(32);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(3, M_PI);
    const VecQ qdot = random.vector(3, 2.0);
    MatXQ j_fd(3, 3);
    for (int c = 0; c < 3; ++c) {
      const VecQ dq = kFdStep * VecQ::Unit(3, c);
      j_fd.col(c) = (omni.forward_kinematics(q + dq) - omni.forward_kinematics(q - dq)) / (2 * kFdStep);
    }
    EXPECT_TRUE(matrices_near(omni.jacobian(q), j_fd, 1e-9));
    const MatXQ jdot_fd = (omni.jacobian(q + kFdStep * qdot) - omni.jacobian(q - kFdStep * qdot)) / (2 * kFdStep);
    EXPECT_TRUE(matrices_near(omni.jacobian_derivative(q, qdot), jdot_fd, 1e-9));
  }
}

TEST(OmniModel, ManipulabilityIsDetJSquaredWithExactGradientAndRate) {
  const OmniModel omni;
  test::RandomStates random(33);
  VecQ grad, rate, grad_p, grad_m, unused;
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(3, M_PI);
    const VecQ qdot = random.vector(3, 2.0);
    const double w = omni.manipulability(q, qdot, grad, rate);
    const MatXQ j = omni.jacobian(q);
    EXPECT_NEAR(w, (j * j.transpose()).determinant(), 1e-16);
    VecQ grad_fd(3);
    for (int c = 0; c < 3; ++c) {
      const VecQ dq = kFdStep * VecQ::Unit(3, c);
      const MatXQ jp = omni.jacobian(q + dq), jm = omni.jacobian(q - dq);
      grad_fd[c] = ((jp * jp.transpose()).determinant() - (jm * jm.transpose()).determinant()) / (2 * kFdStep);
    }
    EXPECT_TRUE(matrices_near(grad, grad_fd, 1e-12));
    omni.manipulability(q + kFdStep * qdot, qdot, grad_p, unused);
    omni.manipulability(q - kFdStep * qdot, qdot, grad_m, unused);
    EXPECT_TRUE(matrices_near(rate, (grad_p - grad_m) / (2 * kFdStep), 1e-12));
  }
}

TEST(OmniModel, GravityMatchesHandComputedTorques) {
  const OmniModel omni;
  const OmniParameters& p = omni.parameters();
  // Upper arm level (q2 = 0), lower arm hanging (q3 = 0): the shoulder carries both arms' weight
  // at their lever arms, the elbow none.
  VecQ q(3);
  q << 0.4, 0.0, 0.0;
  const VecQ g = omni.bias_torque(q, VecQ::Zero(3));
  EXPECT_NEAR(g[0], 0.0, 1e-15);
  EXPECT_NEAR(g[1], p.gravity * (p.m2 * p.l1 / 2 + p.m3 * p.l1), 1e-14);
  EXPECT_NEAR(g[2], 0.0, 1e-15);
  // Both arms level, pointing forward (q2 = 0, q3 = pi/2): the elbow carries m3 g l2 / 2.
  q << 0.0, 0.0, M_PI / 2;
  const VecQ g2 = omni.bias_torque(q, VecQ::Zero(3));
  EXPECT_NEAR(g2[2], p.gravity * p.m3 * p.l2 / 2, 1e-14);
  EXPECT_NEAR(g2[1], p.gravity * (p.m2 * p.l1 / 2 + p.m3 * (p.l1 + p.l2 / 2)), 1e-14);
}

TEST(OmniModel, MassMatrixIsSymmetricPositiveDefiniteAndDecoupledInYaw) {
  const OmniModel omni;
  test::RandomStates random(34);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random_configuration(omni, random);
    const MatQQ m = omni.mass_matrix(q);
    EXPECT_TRUE(matrices_near(m, m.transpose(), 1e-18));
    EXPECT_EQ(Eigen::LLT<MatQQ>(m).info(), Eigen::Success);
    // The arm moves in a vertical plane through the yaw axis: yaw and pitch do not couple.
    EXPECT_NEAR(m(0, 1), 0.0, 1e-18);
    EXPECT_NEAR(m(0, 2), 0.0, 1e-18);
  }
}

TEST(OmniModel, InverseKinematicsRoundTripsInsideTheJointRanges) {
  const OmniModel omni;
  test::RandomStates random(35);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random_configuration(omni, random);
    const double rho = omni.parameters().l1 * std::cos(q[1]) + omni.parameters().l2 * std::sin(q[1] + q[2]);
    if (rho <= 0.0) continue;  // the tip behind the yaw axis: the same point as yaw + pi
    const auto solved = omni.inverse_kinematics(omni.forward_kinematics(q));
    ASSERT_TRUE(solved.has_value()) << q.transpose();
    EXPECT_TRUE(matrices_near(*solved, q, 1e-9));
  }
}

TEST(OmniModel, InverseKinematicsRejectsPointsOutsideTheWorkspace) {
  const OmniModel omni;
  const double reach = omni.parameters().l1 + omni.parameters().l2;
  EXPECT_FALSE(omni.inverse_kinematics(Eigen::Vector3d(0.0, 0.0, 1.01 * reach)).has_value());
  // Reachable by the links but behind the base: yaw beyond its range.
  EXPECT_FALSE(omni.inverse_kinematics(Eigen::Vector3d(0.0, 0.15, -0.1)).has_value());
  // The paper's path (mm): (60 sin, 150 + 40 cos, 80) is inside.
  for (double t = 0.0; t < 10.0; t += 0.1) {
    const Eigen::Vector3d x(0.060 * std::sin(0.2 * M_PI * t), 0.150 + 0.040 * std::cos(0.2 * M_PI * t), 0.080);
    EXPECT_TRUE(omni.inverse_kinematics(x).has_value()) << "t = " << t;
  }
}

TEST(OmniModel, RejectsBadParameters) {
  OmniParameters p;
  p.m3 = 0.0;
  EXPECT_THROW(OmniModel{p}, std::invalid_argument);
  p = {};
  p.q2_max = p.q2_min;
  EXPECT_THROW(OmniModel{p}, std::invalid_argument);
}

}  // namespace
}  // namespace tasksync
