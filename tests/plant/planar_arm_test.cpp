// PlanarArmModel against KDL (an independent implementation) and against finite differences.

#include "tasksync/plant/planar_arm.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "arms.hpp"
#include "eigen_compare.hpp"
#include "tasksync/plant/kdl_reference.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

constexpr double kFdStep = 1e-6;
constexpr int kSamples = 50;

class PlanarArmTest : public ::testing::TestWithParam<int> {
 protected:
  PlanarArmModel model() const {
    switch (GetParam()) {
      case 1: return test::table1_agent1();
      case 2: return test::table1_agent2();
      default: return PlanarArmModel({{0.5, 1.0, 0.02}, {0.4, 0.7, 0.01}, {0.3, 0.5, 0.005},
                                      {0.25, 0.3, 0.004}, {0.2, 0.2, 0.003}});
    }
  }
};

TEST_P(PlanarArmTest, KinematicsMatchKdl) {
  const PlanarArmModel arm = model();
  KdlReference kdl(arm);
  test::RandomStates random(11);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(arm.dof(), M_PI);
    const Eigen::Vector3d tip = kdl.tip_position(q);
    EXPECT_TRUE(matrices_near(arm.forward_kinematics(q), tip.head<2>(), 1e-12));
    EXPECT_NEAR(tip.z(), 0.0, 1e-15);
    EXPECT_TRUE(matrices_near(arm.jacobian(q), kdl.tip_jacobian(q).topRows<2>(), 1e-12));
  }
}

TEST_P(PlanarArmTest, JacobianAndItsRateMatchFiniteDifferences) {
  const PlanarArmModel arm = model();
  test::RandomStates random(12);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(arm.dof(), M_PI);
    const VecQ qdot = random.vector(arm.dof(), 2.0);
    MatXQ j_fd(2, arm.dof());
    for (int c = 0; c < arm.dof(); ++c) {
      VecQ dq = VecQ::Zero(arm.dof());
      dq[c] = kFdStep;
      j_fd.col(c) = (arm.forward_kinematics(q + dq) - arm.forward_kinematics(q - dq)) / (2 * kFdStep);
    }
    EXPECT_TRUE(matrices_near(arm.jacobian(q), j_fd, 1e-8));
    const MatXQ jdot_fd =
        (arm.jacobian(q + kFdStep * qdot) - arm.jacobian(q - kFdStep * qdot)) / (2 * kFdStep);
    EXPECT_TRUE(matrices_near(arm.jacobian_derivative(q, qdot), jdot_fd, 1e-7));
  }
}

TEST_P(PlanarArmTest, DynamicsMatchKdl) {
  const PlanarArmModel arm = model();
  KdlReference kdl(arm);
  test::RandomStates random(13);
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(arm.dof(), M_PI);
    const VecQ qdot = random.vector(arm.dof(), 3.0);
    const MatQQ m = arm.mass_matrix(q);
    EXPECT_TRUE(matrices_near(m, kdl.mass_matrix(q), 1e-12));
    EXPECT_TRUE(matrices_near(m, m.transpose(), 0.0));
    EXPECT_EQ(Eigen::LLT<MatQQ>(m).info(), Eigen::Success) << "M not positive definite";
    EXPECT_TRUE(matrices_near(arm.bias_torque(q, qdot), kdl.coriolis(q, qdot) + kdl.gravity(q), 1e-11));
  }
}

TEST_P(PlanarArmTest, ForwardDynamicsInvertsInverseDynamics) {
  const PlanarArmModel arm = model();
  KdlReference kdl(arm);
  test::RandomStates random(14);
  const VecQ q = random.vector(arm.dof(), M_PI);
  const VecQ qdot = random.vector(arm.dof(), 2.0);
  const VecQ u = random.vector(arm.dof(), 10.0);
  const VecQ qddot = arm.forward_dynamics(q, qdot, u);
  // KDL: M qddot + C qdot + g must give back u.
  EXPECT_TRUE(matrices_near(kdl.mass_matrix(q) * qddot + kdl.coriolis(q, qdot) + kdl.gravity(q), u, 1e-10));
}

TEST_P(PlanarArmTest, ManipulabilityGradientAndRateMatchFiniteDifferences) {
  const PlanarArmModel arm = model();
  test::RandomStates random(15);
  VecQ grad, rate, grad_p, grad_m, unused;
  for (int k = 0; k < kSamples; ++k) {
    const VecQ q = random.vector(arm.dof(), M_PI);
    const VecQ qdot = random.vector(arm.dof(), 2.0);
    const double w = arm.manipulability(q, qdot, grad, rate);
    const MatXQ j = arm.jacobian(q);
    EXPECT_NEAR(w, (j * j.transpose()).determinant(), 1e-12);
    VecQ grad_fd(arm.dof());
    for (int c = 0; c < arm.dof(); ++c) {
      VecQ dq = VecQ::Zero(arm.dof());
      dq[c] = kFdStep;
      const MatXQ jp = arm.jacobian(q + dq), jm = arm.jacobian(q - dq);
      grad_fd[c] = ((jp * jp.transpose()).determinant() - (jm * jm.transpose()).determinant()) / (2 * kFdStep);
    }
    EXPECT_TRUE(matrices_near(grad, grad_fd, 1e-7));
    arm.manipulability(q + kFdStep * qdot, qdot, grad_p, unused);
    arm.manipulability(q - kFdStep * qdot, qdot, grad_m, unused);
    EXPECT_TRUE(matrices_near(rate, (grad_p - grad_m) / (2 * kFdStep), 1e-6));
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, PlanarArmTest, ::testing::Values(1, 2, 5),
                         [](const auto& info) { return "arm" + std::to_string(info.param); });

TEST(PlanarArmModel, RejectsBadLinks) {
  EXPECT_THROW(PlanarArmModel({}), std::invalid_argument);
  EXPECT_THROW(PlanarArmModel({{1.0, -1.0, 0.1}}), std::invalid_argument);
  EXPECT_THROW(PlanarArmModel({{1.0, 1.0, 0.0}}), std::invalid_argument);
  EXPECT_THROW(PlanarArmModel(std::vector<PlanarLink>(kMaxDof + 1, {1.0, 1.0, 0.1})), std::invalid_argument);
}

}  // namespace
}  // namespace tasksync
