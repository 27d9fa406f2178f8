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
#include "subtasks.hpp"
#include "tasksync/control/task_space_controller.hpp"
#include "tasksync/plant/urdf_arm.hpp"
#include "urdf_files.hpp"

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

/// Liegeois' z(q) = (1/n) sum ((q_i - a_i) / (a_i - q_i,max))^2, written out from the paper.
double liegeois(const VecQ& q, const std::vector<double>& lower, const std::vector<double>& upper) {
  double z = 0.0;
  for (int i = 0; i < q.size(); ++i) {
    const double a = 0.5 * (lower[i] + upper[i]);
    z += std::pow((q[i] - a) / (a - upper[i]), 2);
  }
  return z / static_cast<double>(q.size());
}

/// Joint origins and the tip of a planar arm from its link lengths alone (not chain_points),
/// with `between` evenly spaced points on each link.
std::vector<Eigen::Vector2d> planar_points(const PlanarArmModel& arm, const VecQ& q, int between) {
  std::vector<Eigen::Vector2d> points{Eigen::Vector2d::Zero()};
  double phi = 0.0;
  for (int a = 0; a < arm.dof(); ++a) {
    phi += q[a];
    const Eigen::Vector2d link = arm.links()[a].length * Eigen::Vector2d(std::cos(phi), std::sin(phi));
    const Eigen::Vector2d start = points.back();
    for (int i = 1; i <= between; ++i) points.push_back(start + link * i / (between + 1.0));
    points.push_back(start + link);
  }
  return points;
}

/// A sphere and a plane near the workspace, an influence that reaches most configurations.
Subtask obstacle_term(int between) {
  Subtask s;
  s.kind = Subtask::Kind::kObstacleAvoidance;
  s.gain = 1.5;
  s.clearance = 0.1;
  s.influence = 1.2;
  s.link_points = between;
  Obstacle sphere;
  sphere.centre = Eigen::Vector2d(0.6, 0.4);
  sphere.radius = 0.2;
  Obstacle plane;
  plane.shape = Obstacle::Shape::kPlane;
  plane.point = Eigen::Vector2d(0.0, -0.3);
  plane.normal = Eigen::Vector2d(0.0, 1.0);
  s.obstacles = {sphere, plane};
  return s;
}

/// The barrier's cost from the distances, written out: ((rho - d)/(rho - c))^3 inside rho.
double obstacle_cost(const PlanarArmModel& arm, const VecQ& q, int between) {
  const Subtask s = obstacle_term(between);
  double cost = 0.0;
  for (const Eigen::Vector2d& p : planar_points(arm, q, between)) {
    const double to_sphere = (p - Eigen::Vector2d(0.6, 0.4)).norm() - 0.2, to_plane = p.y() + 0.3;
    for (double d : {to_sphere, to_plane}) {
      if (d < s.influence) cost += std::pow((s.influence - d) / (s.influence - s.clearance), 3);
    }
  }
  return cost;
}

Subtask limits_term() {
  Subtask s;
  s.kind = Subtask::Kind::kJointLimits;
  s.gain = 4.0;
  s.lower = {-2.0, -1.0, -2.5, -0.5, -3.0};
  s.upper = {2.5, 2.0, 1.0, 3.0, 3.0};
  return s;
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
      return {"paper_centering", test::table1_agent1(), test::centring_term(20.0, {0}, {1.0}),
              [](const ArmModel&, const VecQ& q) { return 0.5 * (q[0] - 1.0) * (q[0] - 1.0); }};
    case 1:  // two joints, and joints left out must stay free
      return {"two_joint_centering", five_link(), test::centring_term(3.5, {1, 4}, {0.3, -0.6}),
              [](const ArmModel&, const VecQ& q) {
                return 0.5 * ((q[1] - 0.3) * (q[1] - 0.3) + (q[4] + 0.6) * (q[4] + 0.6));
              }};
    case 2:  // the paper's agent 4: ascent in det(J J^T)
      return {"manipulability", test::table1_agent4(), test::manipulability_term(1.0),
              [](const ArmModel& arm, const VecQ& q) { return -manipulability_of(arm, q); }};
    case 3:
      return {"manipulability_gain", five_link(), test::manipulability_term(2.5),
              [](const ArmModel& arm, const VecQ& q) { return -manipulability_of(arm, q); }};
    case 4:
      return {"joint_limits", five_link(), limits_term(), [](const ArmModel&, const VecQ& q) {
                const Subtask s = limits_term();
                return liegeois(q, s.lower, s.upper);
              }};
    case 5:  // joint origins and the tip only
      return {"obstacles", five_link(), obstacle_term(0), [](const ArmModel& arm, const VecQ& q) {
                return obstacle_cost(static_cast<const PlanarArmModel&>(arm), q, 0);
              }};
    default:  // and two points on every link
      return {"obstacles_between", five_link(), obstacle_term(2), [](const ArmModel& arm, const VecQ& q) {
                return obstacle_cost(static_cast<const PlanarArmModel&>(arm), q, 2);
              }};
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

INSTANTIATE_TEST_SUITE_P(Subtasks, SubtaskTest, ::testing::Values(0, 1, 2, 3, 4, 5, 6),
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
  const Subtask centring = test::centring_term(3.5, {1, 4}, {0.3, -0.6});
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

namespace tasksync {
namespace {

// A list's psi is the sum of its terms', and one term is that term to the bit (the map form).
TEST(Subtask, AListSumsItsTermsAndOneTermIsItself) {
  const PlanarArmModel arm = five_link();
  const std::vector<Subtask> terms{test::centring_term(3.5, {1, 4}, {0.3, -0.6}), limits_term(),
                                   obstacle_term(1)};
  test::RandomStates random(31);
  for (int k = 0; k < 20; ++k) {
    const VecQ q = random.vector(5, M_PI), qdot = random.vector(5, 2.0);
    VecQ psi, psi_dot;
    evaluate_subtasks(terms, arm, q, qdot, psi, psi_dot);
    VecQ sum = VecQ::Zero(5), sum_dot = VecQ::Zero(5);
    for (const Subtask& t : terms) {
      const Psi one = evaluate(t, arm, q, qdot);
      sum += one.value;
      sum_dot += one.rate;
    }
    EXPECT_TRUE(matrices_near(psi, sum, 1e-12 * (1.0 + sum.norm())));
    EXPECT_TRUE(matrices_near(psi_dot, sum_dot, 1e-12 * (1.0 + sum_dot.norm())));
    evaluate_subtasks({terms[2]}, arm, q, qdot, psi, psi_dot);
    const Psi alone = evaluate(terms[2], arm, q, qdot);
    EXPECT_TRUE(matrices_near(psi, alone.value, 0.0));
    EXPECT_TRUE(matrices_near(psi_dot, alone.rate, 0.0));
  }
}

// The barrier: 1 at the clearance, 0 with its slope and curvature at the influence distance
// (C^2 there), and its derivatives against central differences.
TEST(Subtask, BarrierValuesAndDerivatives) {
  EXPECT_DOUBLE_EQ(obstacle_barrier(0.1, 0.1, 0.5).value, 1.0);
  const Barrier edge = obstacle_barrier(0.5 - 1e-9, 0.1, 0.5);
  EXPECT_LT(edge.value, 1e-20);
  EXPECT_LT(std::abs(edge.slope), 1e-15);
  EXPECT_LT(std::abs(edge.curvature), 1e-7);
  const Barrier beyond = obstacle_barrier(0.7, 0.1, 0.5);
  EXPECT_EQ(beyond.value, 0.0);
  for (double d : {-0.2, 0.0, 0.05, 0.1, 0.3, 0.49}) {
    const Barrier b = obstacle_barrier(d, 0.1, 0.5);
    const double h = 1e-6;
    const Barrier plus = obstacle_barrier(d + h, 0.1, 0.5), minus = obstacle_barrier(d - h, 0.1, 0.5);
    EXPECT_NEAR(b.slope, (plus.value - minus.value) / (2 * h), 1e-7 * (1.0 + std::abs(b.slope)));
    EXPECT_NEAR(b.curvature, (plus.slope - minus.slope) / (2 * h), 1e-6 * (1.0 + std::abs(b.curvature)));
  }
}

// Distances and their gradients and Hessians against central differences, in 3-D.
TEST(Subtask, ObstacleDistanceDerivatives) {
  Obstacle sphere;
  sphere.centre = Eigen::Vector3d(0.2, -0.1, 0.4);
  sphere.radius = 0.3;
  Obstacle plane;
  plane.shape = Obstacle::Shape::kPlane;
  plane.point = Eigen::Vector3d(0.0, 0.0, 0.1);
  plane.normal = Eigen::Vector3d(1.0, 2.0, 2.0) / 3.0;
  test::RandomStates random(32);
  for (const Obstacle& o : {sphere, plane}) {
    for (int k = 0; k < 10; ++k) {
      const VecX p = random.vector(3, 1.0).head(3);
      VecX grad, g_plus, g_minus;
      MatXX hess, h_scratch;
      obstacle_distance(o, p, grad, hess);
      for (int c = 0; c < 3; ++c) {
        VecX dp = VecX::Zero(3);
        dp[c] = 1e-6;
        const double plus = obstacle_distance(o, p + dp, g_plus, h_scratch);
        const double minus = obstacle_distance(o, p - dp, g_minus, h_scratch);
        EXPECT_NEAR(grad[c], (plus - minus) / 2e-6, 1e-8);
        EXPECT_TRUE(matrices_near(hess.col(c), (g_plus - g_minus) / 2e-6, 1e-6));
      }
    }
  }
  VecX grad;
  MatXX hess;
  EXPECT_NEAR(obstacle_distance(sphere, Eigen::Vector3d(0.2, -0.1, 1.0), grad, hess), 0.3, 1e-15);
  EXPECT_NEAR(obstacle_distance(plane, Eigen::Vector3d(1.0, 0.0, 0.1), grad, hess), 1.0 / 3.0, 1e-15);
}

// Chain points of planar arms and URDF chains (revolute and prismatic): the tip is X = h(q) with
// J and J', every point's Jacobian is the difference quotient of its position, its rate that of
// the Jacobian along qdot; joint 1's origin does not move.
TEST(Subtask, ChainPointsAgainstCentralDifferences) {
  const PlanarArmModel planar = five_link();
  const UrdfArmModel panda(test::load_robot("panda.urdf", "base", "tool", {0, 0, -9.81}), UrdfTask::kPosition);
  const UrdfArmModel mixed(test::load_mixed_chain(), UrdfTask::kPosition);
  const UrdfArmModel mixed_planar(test::load_mixed_chain(), UrdfTask::kPlanar);
  test::RandomStates random(33);
  for (const ArmModel* arm : std::vector<const ArmModel*>{&planar, &panda, &mixed, &mixed_planar}) {
    const int n = arm->dof();
    for (int k = 0; k < 10; ++k) {
      const VecQ q = random.vector(n, 1.0), qdot = random.vector(n, 2.0);
      std::vector<ChainPoint> points;
      arm->chain_points(q, qdot, points);
      ASSERT_EQ(points.size(), static_cast<size_t>(n + 1));
      EXPECT_TRUE(matrices_near(points.back().x, arm->forward_kinematics(q), 1e-14));
      EXPECT_TRUE(matrices_near(points.back().j, arm->jacobian(q), 1e-13));
      EXPECT_TRUE(matrices_near(points.back().j_dot, arm->jacobian_derivative(q, qdot), 1e-12));
      const double h = 1e-6;
      std::vector<ChainPoint> plus, minus;
      for (int c = 0; c < n; ++c) {
        VecQ dq = VecQ::Zero(n);
        dq[c] = h;
        arm->chain_points(q + dq, qdot, plus);
        arm->chain_points(q - dq, qdot, minus);
        for (int p = 0; p <= n; ++p) {
          EXPECT_TRUE(matrices_near(points[p].j.col(c), (plus[p].x - minus[p].x) / (2 * h), 1e-8)) << p << " " << c;
        }
      }
      arm->chain_points(q + h * qdot, qdot, plus);
      arm->chain_points(q - h * qdot, qdot, minus);
      for (int p = 0; p <= n; ++p) {
        EXPECT_TRUE(matrices_near(points[p].j_dot, (plus[p].j - minus[p].j) / (2 * h), 1e-7)) << p;
      }
    }
  }
}

// Through the controller: with every sub-task at once, the null-space term leaves J qdot alone,
// J v = e = Xd' - Lambda X~ to rounding, the same as with no sub-task.
TEST(Subtask, NullSpaceTermLeavesTheTaskVelocityUnchanged) {
  const PlanarArmModel arm = five_link();
  const PlanarArmRegressor regressor(arm.dof(), arm.gravity());
  const auto gains = [&](std::vector<Subtask> subtasks) {
    return ControllerGains{VecQ::Constant(5, 5.0), VecX::Constant(2, 10.0), VecX::Constant(2, 2.0),
                           VecP::Constant(regressor.parameter_count(), 0.01), std::move(subtasks)};
  };
  const TaskSpaceController with(arm, regressor,
                                 gains({test::manipulability_term(1.0), limits_term(), obstacle_term(1)}));
  const TaskSpaceController without(arm, regressor, gains({}));
  const TrajectorySample desired{Eigen::Vector2d(0.8, 0.6), Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(0.0, 0.3)};
  test::RandomStates random(34);
  int moved = 0;
  for (int k = 0; k < 30; ++k) {
    const VecQ q = random.vector(5, M_PI), qdot = random.vector(5, 2.0);
    ControllerState a = with.make_state(PlanarArmRegressor::true_parameters(arm));
    ControllerState b = without.make_state(PlanarArmRegressor::true_parameters(arm));
    if (with.compute_output({q, qdot}, desired, a) != StepStatus::kOk) continue;
    ASSERT_EQ(without.compute_output({q, qdot}, desired, b), StepStatus::kOk);
    const VecX jv_a = a.j * a.v, jv_b = b.j * b.v;
    EXPECT_TRUE(matrices_near(jv_a, jv_b, 1e-10 * (1.0 + jv_b.norm())));
    EXPECT_TRUE(matrices_near(a.r, b.r, 1e-10 * (1.0 + b.r.norm())));
    if ((a.v - b.v).norm() > 1e-3) ++moved;  // the sub-tasks act, in the null space
  }
  EXPECT_GT(moved, 20);
}

}  // namespace
}  // namespace tasksync
