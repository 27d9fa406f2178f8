// Y(q, qdot, v, a) Theta against KDL's M a + C v + g, and the Christoffel property of its C.

#include "tasksync/control/regressor.hpp"

#include <gtest/gtest.h>

#include "arms.hpp"
#include "eigen_compare.hpp"
#include "tasksync/plant/kdl_reference.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

VecQ regressor_times_theta(const PlanarArmRegressor& reg, const VecP& theta, const VecQ& q,
                           const VecQ& qdot, const VecQ& v, const VecQ& a) {
  MatQP y;
  reg.compute(q, qdot, v, a, y);
  return y * theta;
}

class RegressorTest : public ::testing::TestWithParam<int> {
 protected:
  PlanarArmModel model() const { return GetParam() == 1 ? test::table1_agent1() : test::table1_agent2(); }
};

TEST_P(RegressorTest, MatchesKdlInverseDynamics) {
  const PlanarArmModel arm = model();
  const PlanarArmRegressor reg(arm.dof(), arm.gravity());
  const VecP theta = PlanarArmRegressor::true_parameters(arm);
  KdlReference kdl(arm);
  test::RandomStates random(21);
  for (int k = 0; k < 100; ++k) {
    const VecQ q = random.vector(arm.dof(), M_PI);
    const VecQ qdot = random.vector(arm.dof(), 3.0);
    const VecQ v = random.vector(arm.dof(), 3.0);
    const VecQ a = random.vector(arm.dof(), 10.0);
    // KDL gives h(x) = C(q, x) x; the Christoffel C(q, qdot) v follows by polarization.
    const VecQ c_v = 0.25 * (kdl.coriolis(q, qdot + v) - kdl.coriolis(q, qdot - v));
    const VecQ expected = kdl.mass_matrix(q) * a + c_v + kdl.gravity(q);
    EXPECT_TRUE(matrices_near(regressor_times_theta(reg, theta, q, qdot, v, a), expected, 1e-9));
  }
}

TEST_P(RegressorTest, MdotMinusTwoCIsSkewSymmetric) {
  const PlanarArmModel arm = model();
  const int n = arm.dof();
  const PlanarArmRegressor reg(n, arm.gravity());
  const VecP theta = PlanarArmRegressor::true_parameters(arm);
  test::RandomStates random(22);
  for (int k = 0; k < 20; ++k) {
    const VecQ q = random.vector(n, M_PI);
    const VecQ qdot = random.vector(n, 3.0);
    // C(q, qdot) column by column from the regressor: C e_c = Y(q, qdot, e_c, 0) Theta - g.
    const VecQ zero = VecQ::Zero(n);
    const VecQ g = regressor_times_theta(reg, theta, q, qdot, zero, zero);
    MatQQ c(n, n);
    for (int col = 0; col < n; ++col) {
      c.col(col) = regressor_times_theta(reg, theta, q, qdot, VecQ::Unit(n, col), zero) - g;
    }
    constexpr double h = 1e-6;
    const MatQQ m_dot = (arm.mass_matrix(q + h * qdot) - arm.mass_matrix(q - h * qdot)) / (2 * h);
    const MatQQ n_matrix = m_dot - 2.0 * c;
    EXPECT_TRUE(matrices_near(n_matrix + n_matrix.transpose(), MatQQ::Zero(n, n), 1e-7));
  }
}

INSTANTIATE_TEST_SUITE_P(Arms, RegressorTest, ::testing::Values(1, 2),
                         [](const auto& info) { return "agent" + std::to_string(info.param); });

TEST(PlanarArmRegressor, ParameterLayout) {
  const PlanarArmRegressor two(2, 9.8), three(3, 9.8);
  EXPECT_EQ(two.parameter_count(), 5);
  EXPECT_EQ(three.parameter_count(), 9);
  EXPECT_EQ(three.parameter_name(0), "D11");
  EXPECT_EQ(three.parameter_name(3), "D12");
  EXPECT_EQ(three.parameter_name(5), "D23");
  EXPECT_EQ(three.parameter_name(6), "G1");
  EXPECT_EQ(three.parameter_kind(5), ParameterKind::kInertial);
  EXPECT_EQ(three.parameter_kind(6), ParameterKind::kGravity);
  // D_12 = l_1 G_2 for Table I agent 2: G_2 = m_2 l_2/2 = 0.42, D_12 = 1.5 * 0.42.
  const VecP theta = PlanarArmRegressor::true_parameters(test::table1_agent2());
  EXPECT_NEAR(theta[2], 1.5 * 0.6 * 0.7, 1e-15);
  EXPECT_NEAR(theta[4], 0.6 * 0.7, 1e-15);
  EXPECT_NEAR(theta[3], 1.2 * 0.75 + 1.5 * 0.6, 1e-15);
}

}  // namespace
}  // namespace tasksync
