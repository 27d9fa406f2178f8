// The task-space controller: eq. 6/7/20/21 identities, a = dv/dt, and the passivity of Lemma 1
// (eq. 11 and 14) along a simulated trajectory with KDL's mass matrix as ground truth.

#include "tasksync/control/task_space_controller.hpp"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>

#include "arms.hpp"
#include "eigen_compare.hpp"
#include "subtasks.hpp"
#include "tasksync/plant/arm_plant.hpp"
#include "tasksync/plant/kdl_reference.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

const SinusoidTrajectory kPaperPath{Eigen::Vector2d(1.2, 1.0),
                                    Eigen::Vector2d(0.5, 0.3), Eigen::Vector2d(1.0, 1.0),
                                    Eigen::Vector2d(0.0, M_PI / 2)};

ControllerGains paper_gains(int n, int p, std::vector<Subtask> subtasks = {}) {
  return {VecQ::Constant(n, 5.0), VecX::Constant(2, 10.0), VecX::Constant(2, 2.0),
          VecP::Constant(p, 0.01), std::move(subtasks)};
}

struct ArmUnderControl {
  PlanarArmModel arm;
  PlanarArmRegressor regressor;
  TaskSpaceController controller;
  ArmUnderControl(PlanarArmModel model, std::vector<Subtask> subtasks)
      : arm(std::move(model)),
        regressor(arm.dof(), arm.gravity()),
        controller(arm, regressor, paper_gains(arm.dof(), regressor.parameter_count(), std::move(subtasks))) {}
  ControllerState output(const VecQ& q, const VecQ& qdot, double t) const {
    ControllerState s = controller.make_state(PlanarArmRegressor::true_parameters(arm));
    EXPECT_EQ(controller.compute_output({q, qdot}, kPaperPath.at(t), s), StepStatus::kOk);
    return s;
  }
};

std::vector<Subtask> centering() { return {test::centring_term(20.0, {0}, {1.0})}; }
std::vector<Subtask> manipulability() { return {test::manipulability_term(1.0)}; }

class ControllerIdentities : public ::testing::TestWithParam<int> {
 protected:
  ArmUnderControl make() const {
    switch (GetParam()) {
      case 0: return ArmUnderControl(test::table1_agent2(), {});
      case 1: return ArmUnderControl(test::table1_agent1(), centering());
      default: return ArmUnderControl(test::table1_agent4(), manipulability());
    }
  }
};

TEST_P(ControllerIdentities, OutputIsTaskSpaceErrorCombination) {
  const ArmUnderControl s = make();
  test::RandomStates random(41);
  for (int k = 0; k < 20; ++k) {
    const VecQ q = random.vector(s.arm.dof(), M_PI);
    const VecQ qdot = random.vector(s.arm.dof(), 2.0);
    const double t = random.scalar(0.0, 10.0);
    const ControllerState st = s.output(q, qdot, t);
    const TrajectorySample d = kPaperPath.at(t);
    const VecX x_tilde = s.arm.forward_kinematics(q) - d.x;
    const VecX x_tilde_dot = s.arm.jacobian(q) * qdot - d.xdot;
    EXPECT_TRUE(matrices_near(st.r, x_tilde_dot + 10.0 * x_tilde, 1e-10));  // eq. (7)
    // J v = Xd' - Lambda X~ whatever the sub-task (J (I - J+ J) = 0).
    EXPECT_TRUE(matrices_near(s.arm.jacobian(q) * st.v, d.xdot - 10.0 * x_tilde, 1e-10));
    // eq. (21): e_N lies in the null space of J, and equals (I - J+J) s.
    EXPECT_TRUE(matrices_near(s.arm.jacobian(q) * st.subtask_error, VecX::Zero(2), 1e-10));
    const MatXQ j = s.arm.jacobian(q);
    const MatQQ projector = MatQQ::Identity(s.arm.dof(), s.arm.dof()) -
                            j.completeOrthogonalDecomposition().pseudoInverse() * j;
    EXPECT_TRUE(matrices_near(st.subtask_error, projector * st.s, 1e-9));
  }
}

TEST_P(ControllerIdentities, AccelerationIsTheTimeDerivativeOfV) {
  const ArmUnderControl s = make();
  test::RandomStates random(42);
  constexpr double h = 1e-6;
  for (int k = 0; k < 20; ++k) {
    const VecQ q = random.vector(s.arm.dof(), M_PI);
    const VecQ qdot = random.vector(s.arm.dof(), 2.0);
    const double t = random.scalar(0.0, 10.0);
    // v depends on q and t only: central difference along (qdot, 1).
    const VecQ v_plus = s.output(q + h * qdot, qdot, t + h).v;
    const VecQ v_minus = s.output(q - h * qdot, qdot, t - h).v;
    const VecQ a = s.output(q, qdot, t).a;
    EXPECT_TRUE(matrices_near(a, (v_plus - v_minus) / (2 * h), 1e-5 * (1.0 + a.norm())));
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, ControllerIdentities, ::testing::Values(0, 1, 2), [](const auto& info) {
  return std::string(info.param == 0 ? "two_link" : info.param == 1 ? "centering" : "manipulability");
});

TEST(TaskSpaceController, NonRedundantVelocityUsesTheJacobianInverse) {
  const ArmUnderControl s(test::table1_agent2(), {});
  VecQ q(2), qdot(2);
  q << 0.5, 0.8;
  qdot << 0.1, -0.2;
  const ControllerState st = s.output(q, qdot, 0.3);
  const TrajectorySample d = kPaperPath.at(0.3);
  const VecX e = d.xdot - 10.0 * (s.arm.forward_kinematics(q) - d.x);
  EXPECT_TRUE(matrices_near(st.v, s.arm.jacobian(q).inverse() * e, 1e-12));  // eq. (6)
}

TEST(TaskSpaceController, ReportsSingularConfiguration) {
  const ArmUnderControl s(test::table1_agent2(), {});
  ControllerState st = s.controller.make_state(PlanarArmRegressor::true_parameters(s.arm));
  EXPECT_EQ(s.controller.compute_output({VecQ::Zero(2), VecQ::Zero(2)}, kPaperPath.at(0), st),
            StepStatus::kSingular);
}

TEST(TaskSpaceController, RejectsWrongGainSizes) {
  const PlanarArmModel arm = test::table1_agent2();
  const PlanarArmRegressor reg(2, 9.8);
  ControllerGains gains = paper_gains(2, 5);
  gains.kt = VecQ::Constant(3, 5.0);
  EXPECT_THROW(TaskSpaceController(arm, reg, gains), std::invalid_argument);
  gains = paper_gains(2, 5);
  gains.gamma_inv[1] = -1.0;
  EXPECT_THROW(TaskSpaceController(arm, reg, gains), std::invalid_argument);
}

// Lemma 1: along the closed loop, V(t) - V(0) = int (r^T tau - s^T Kt s - X~^T KJ Lambda X~) dt,
// with V = 1/2 (s^T M s + X~^T KJ X~ + Theta~^T Gamma Theta~) (eq. 11, 14). The external tau is an
// arbitrary signal; M comes from KDL.
class PassivityTest : public ::testing::TestWithParam<int> {};

TEST_P(PassivityTest, StorageFunctionBalance) {
  const ArmUnderControl s = GetParam() == 2 ? ArmUnderControl(test::table1_agent2(), {}) : ArmUnderControl(test::table1_agent1(), centering());
  const int n = s.arm.dof();
  KdlReference kdl(s.arm);
  ArmPlant plant(s.arm, 1);
  ArmState arm{VecQ(n), VecQ::Zero(n)};
  if (n == 2) arm.q << 0.5, 0.8; else arm.q << 0.8, 1.2, 0.4;
  const VecP theta = PlanarArmRegressor::true_parameters(s.arm);
  ControllerState st = s.controller.make_state(0.8 * theta);
  const ControllerGains& g = s.controller.gains();

  auto storage = [&](const ControllerState& c, const ArmState& a) {
    const VecP theta_tilde = c.theta_hat - theta;
    return 0.5 * (c.s.dot(kdl.mass_matrix(a.q) * c.s) + c.x_tilde.dot(g.kj.asDiagonal() * c.x_tilde) +
                  theta_tilde.dot(g.gamma_inv.cwiseInverse().asDiagonal() * theta_tilde));
  };
  auto supply_and_dissipation = [&](const ControllerState& c, const VecX& tau) {
    return c.r.dot(tau) - c.s.dot(g.kt.asDiagonal() * c.s) -
           c.x_tilde.dot(g.kj.asDiagonal() * (g.lambda.asDiagonal() * c.x_tilde));
  };
  constexpr double dt = 1e-4;
  double integral = 0.0, supplied = 0.0, previous_rate = 0.0, previous_supply = 0.0, v0 = 0.0;
  double scale = 0.0;
  for (int k = 0; k <= 20000; ++k) {  // 2 s
    const double t = k * dt;
    ASSERT_EQ(s.controller.compute_output(arm, kPaperPath.at(t), st), StepStatus::kOk);
    const VecX tau = Eigen::Vector2d(3.0 * std::sin(2 * t), -2.0 * std::cos(3 * t));
    s.controller.compute_torque(tau, st);
    const double rate = supply_and_dissipation(st, tau);
    const double supply = st.r.dot(tau);
    if (k == 0) {
      v0 = storage(st, arm);
    } else {  // trapezoid rule
      integral += 0.5 * dt * (rate + previous_rate);
      supplied += 0.5 * dt * (supply + previous_supply);
      scale += dt * std::abs(rate);
    }
    previous_rate = rate;
    previous_supply = supply;
    if (k == 20000) {
      const double delta_v = storage(st, arm) - v0;
      EXPECT_NEAR(delta_v, integral, 2e-3 * scale) << "V(0) " << v0 << ", int |rate| " << scale;
      EXPECT_LE(delta_v, supplied + 2e-3 * scale);  // passivity: V grows at most by the supply
      EXPECT_LT(delta_v, 0.0);                    // here dissipation dominates
      break;
    }
    s.controller.update_parameters(dt, st);
    plant.advance(arm, st.u, dt);
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, PassivityTest, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "_link"; });

}  // namespace
}  // namespace tasksync
