// Null-space sub-tasks (paper Section III.C, eq. 20-21): psi against central differences of the
// scalar cost it descends, psi_dot against differences of psi along qdot, and what the projection
// (I - J+ J) does with psi: nothing in the task space to first order, descent in the cost.

#include "tasksync/control/subtask.hpp"

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <cmath>
#include <functional>

#include "arms.hpp"
#include "eigen_compare.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

constexpr double kFdStep = 1e-6;

/// Central-difference gradient of a scalar function of q.
VecQ gradient_fd(const std::function<double(const VecQ&)>& f, const VecQ& q) {
  VecQ grad(q.size());
  for (int c = 0; c < q.size(); ++c) {
    VecQ dq = VecQ::Zero(q.size());
    dq[c] = kFdStep;
    grad[c] = (f(q + dq) - f(q - dq)) / (2 * kFdStep);
  }
  return grad;
}

/// det(J J^T) for the planar arms' 2 x n Jacobian, by the 2 x 2 closed form.
double manipulability_of(const ArmModel& arm, const VecQ& q) {
  const MatXQ j = arm.jacobian(q);
  const double a = j.row(0).squaredNorm(), b = j.row(0).dot(j.row(1)), d = j.row(1).squaredNorm();
  return a * d - b * b;
}

/// I - J+ J with J+ from a complete orthogonal decomposition, not the controller's closed form.
Eigen::MatrixXd null_projector(const ArmModel& arm, const VecQ& q) {
  const Eigen::MatrixXd j = arm.jacobian(q);
  return Eigen::MatrixXd::Identity(arm.dof(), arm.dof()) - j.completeOrthogonalDecomposition().pseudoInverse() * j;
}

struct Psi {
  VecQ value, rate;
};
Psi evaluate(const Subtask& subtask, const ArmModel& arm, const VecQ& q, const VecQ& qdot) {
  Psi out;
  evaluate_subtask(subtask, arm, q, qdot, out.value, out.rate);
  return out;
}

/// A 5-link arm, so the null space has dimension 3.
PlanarArmModel five_link() {
  return PlanarArmModel({{0.5, 1.0, 0.02}, {0.4, 0.7, 0.01}, {0.3, 0.5, 0.005}, {0.25, 0.3, 0.004},
                         {0.2, 0.2, 0.003}});
}

/// A sub-task with the scalar cost it descends: psi = -gain * grad cost.
struct SubtaskCase {
  const char* name;
  PlanarArmModel arm;
  Subtask subtask;
  std::function<double(const ArmModel&, const VecQ&)> cost;
};

SubtaskCase make_case(int index) {
  switch (index) {
    case 0:  // the paper's agent 1: psi_1 = -20 (q_11 - 1)
      return {"paper_centering", test::table1_agent1(), {Subtask::Kind::kJointCentering, 20.0, {0}, {1.0}},
              [](const ArmModel&, const VecQ& q) { return 0.5 * (q[0] - 1.0) * (q[0] - 1.0); }};
    case 1:  // two joints, and joints left out must stay free
      return {"two_joint_centering", five_link(), {Subtask::Kind::kJointCentering, 3.5, {1, 4}, {0.3, -0.6}},
              [](const ArmModel&, const VecQ& q) {
                return 0.5 * ((q[1] - 0.3) * (q[1] - 0.3) + (q[4] + 0.6) * (q[4] + 0.6));
              }};
    case 2:  // the paper's agent 4: ascent in det(J J^T)
      return {"manipulability", test::table1_agent4(), {Subtask::Kind::kManipulability, 1.0, {}, {}},
              [](const ArmModel& arm, const VecQ& q) { return -manipulability_of(arm, q); }};
    default:
      return {"manipulability_gain", five_link(), {Subtask::Kind::kManipulability, 2.5, {}, {}},
              [](const ArmModel& arm, const VecQ& q) { return -manipulability_of(arm, q); }};
  }
}

class SubtaskTest : public ::testing::TestWithParam<int> {
 protected:
  const SubtaskCase c_ = make_case(GetParam());
  double cost(const VecQ& q) const { return c_.cost(c_.arm, q); }
  /// Seeded states away from singularities (det(J J^T) > 1e-3).
  template <typename Check>
  void for_states(unsigned seed, Check&& check) const {
    test::RandomStates random(seed);
    int tried = 0;
    for (int k = 0; k < 30; ++tried) {
      ASSERT_LT(tried, 300);
      const VecQ q = random.vector(c_.arm.dof(), M_PI);
      const VecQ qdot = random.vector(c_.arm.dof(), 2.0);
      if (manipulability_of(c_.arm, q) <= 1e-3) continue;
      check(q, qdot);
      ++k;
    }
  }
};

TEST_P(SubtaskTest, PsiIsTheNegativeGainTimesTheCostGradient) {
  for_states(21, [&](const VecQ& q, const VecQ& qdot) {
    const Psi psi = evaluate(c_.subtask, c_.arm, q, qdot);
    ASSERT_EQ(psi.value.size(), c_.arm.dof());
    const VecQ expected = -c_.subtask.gain * gradient_fd([&](const VecQ& x) { return cost(x); }, q);
    EXPECT_TRUE(matrices_near(psi.value, expected, 1e-7 * (1.0 + expected.norm())));
  });
}

TEST_P(SubtaskTest, PsiDotIsTheRateOfPsiAlongQdot) {
  for_states(22, [&](const VecQ& q, const VecQ& qdot) {
    const Psi psi = evaluate(c_.subtask, c_.arm, q, qdot);
    ASSERT_EQ(psi.rate.size(), c_.arm.dof());
    const VecQ plus = evaluate(c_.subtask, c_.arm, q + kFdStep * qdot, qdot).value;
    const VecQ minus = evaluate(c_.subtask, c_.arm, q - kFdStep * qdot, qdot).value;
    const VecQ expected = (plus - minus) / (2 * kFdStep);
    EXPECT_TRUE(matrices_near(psi.rate, expected, 1e-6 * (1.0 + expected.norm())));
  });
}

// The projection used by eq. (20): J (I - J+ J) = 0, a symmetric idempotent, and it leaves
// something of psi (the sub-task is not projected away entirely).
TEST_P(SubtaskTest, ProjectedPsiLiesInTheNullSpace) {
  int nonzero = 0;
  for_states(23, [&](const VecQ& q, const VecQ& qdot) {
    const Eigen::MatrixXd p = null_projector(c_.arm, q);
    const Eigen::VectorXd psi = evaluate(c_.subtask, c_.arm, q, qdot).value;
    const Eigen::MatrixXd j = c_.arm.jacobian(q);
    EXPECT_TRUE(matrices_near(j * p * psi, Eigen::Vector2d::Zero(), 1e-10 * (1.0 + psi.norm())));
    EXPECT_TRUE(matrices_near(p * p, p, 1e-10));
    EXPECT_TRUE(matrices_near(p, p.transpose(), 1e-12));
    if ((p * psi).norm() > 1e-3 * psi.norm()) ++nonzero;
  });
  EXPECT_GT(nonzero, 20);
}

// Moving along (I - J+ J) psi changes X only at second order: halving the step quarters the change,
// while a move along psi itself changes X at first order.
TEST_P(SubtaskTest, ProjectedMotionLeavesTheTaskSpaceToFirstOrder) {
  for_states(24, [&](const VecQ& q, const VecQ& qdot) {
    const Eigen::VectorXd psi = evaluate(c_.subtask, c_.arm, q, qdot).value;
    const VecQ direction = null_projector(c_.arm, q) * psi;
    if (direction.norm() < 1e-3) return;
    const VecQ unit = direction / direction.norm();
    const VecX x = c_.arm.forward_kinematics(q);
    const double eps = 1e-3;
    const double big = (c_.arm.forward_kinematics(q + eps * unit) - x).norm();
    const double small = (c_.arm.forward_kinematics(q + 0.5 * eps * unit) - x).norm();
    EXPECT_LT(big, 10.0 * eps * eps);  // second order, the arm's size is a few metres
    if (big > 1e-12) {
      EXPECT_NEAR(big / small, 4.0, 0.2);
    }
  });
}

// Along the projected psi the cost falls at the rate |(I - J+ J) psi|^2 / gain (P symmetric and
// idempotent): the sub-task is served by what is left of it after the projection.
TEST_P(SubtaskTest, ProjectedPsiDescendsTheCost) {
  for_states(25, [&](const VecQ& q, const VecQ& qdot) {
    const Eigen::VectorXd psi = evaluate(c_.subtask, c_.arm, q, qdot).value;
    const VecQ direction = null_projector(c_.arm, q) * psi;
    const double rate = (cost(q + kFdStep * direction) - cost(q - kFdStep * direction)) / (2 * kFdStep);
    const double expected = -direction.squaredNorm() / c_.subtask.gain;
    EXPECT_NEAR(rate, expected, 1e-6 * (1.0 + std::abs(expected)));
    EXPECT_LE(rate, 1e-9);
  });
}

INSTANTIATE_TEST_SUITE_P(Subtasks, SubtaskTest, ::testing::Values(0, 1, 2, 3),
                         [](const auto& info) { return std::string(make_case(info.param).name); });

TEST(Subtask, NoneIsZeroAndResizesItsOutputs) {
  const PlanarArmModel arm = test::table1_agent1();
  VecQ psi = VecQ::Constant(5, 7.0), psi_dot = VecQ::Constant(1, 7.0);  // stale sizes and values
  evaluate_subtask({}, arm, VecQ::Constant(3, 0.4), VecQ::Constant(3, 1.0), psi, psi_dot);
  EXPECT_TRUE(matrices_near(psi, VecQ::Zero(3), 0.0));
  EXPECT_TRUE(matrices_near(psi_dot, VecQ::Zero(3), 0.0));
}

// Joint centring touches only the listed joints, whatever the others do.
TEST(Subtask, CenteringLeavesUnlistedJointsAtZero) {
  const PlanarArmModel arm = five_link();
  const Subtask centring{Subtask::Kind::kJointCentering, 3.5, {1, 4}, {0.3, -0.6}};
  VecQ q(5), qdot(5);
  q << 2.0, 0.5, -1.0, 0.7, 0.0;
  qdot << 1.0, -2.0, 3.0, -4.0, 5.0;
  const Psi psi = evaluate(centring, arm, q, qdot);
  VecQ expected(5), expected_rate(5);
  expected << 0.0, -3.5 * 0.2, 0.0, 0.0, -3.5 * 0.6;
  expected_rate << 0.0, 7.0, 0.0, 0.0, -17.5;
  EXPECT_TRUE(matrices_near(psi.value, expected, 1e-15));
  EXPECT_TRUE(matrices_near(psi.rate, expected_rate, 1e-15));
}

}  // namespace
}  // namespace tasksync
