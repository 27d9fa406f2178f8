// Y(q, qdot, v, a) Theta against KDL's M a + C v + g, and the Christoffel property of its C.

#include "tasksync/control/regressor.hpp"

#include <gtest/gtest.h>

#include "arms.hpp"
#include "eigen_compare.hpp"
#include "tasksync/plant/kdl_reference.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

VecQ regressor_times_theta(const Regressor& reg, const VecP& theta, const VecQ& q,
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

/// Omni states inside the joint ranges, with rates of the size the experiment sees.
struct OmniSample {
  VecQ q, qdot, v, a;
};
OmniSample omni_sample(const OmniModel& omni, test::RandomStates& random) {
  const JointLimits limits = omni.joint_limits();
  OmniSample s{VecQ(3), random.vector(3, 3.0), random.vector(3, 3.0), random.vector(3, 20.0)};
  for (int j = 0; j < 3; ++j) s.q[j] = random.scalar(limits.lower[j], limits.upper[j]);
  return s;
}

TEST(PhantomOmniRegressor, MatchesKdlInverseDynamics) {
  const OmniModel omni;
  const PhantomOmniRegressor reg;
  const VecP theta = PhantomOmniRegressor::true_parameters(omni.parameters());
  KdlReference kdl(omni.parameters());
  test::RandomStates random(41);
  for (int k = 0; k < 200; ++k) {
    const OmniSample s = omni_sample(omni, random);
    const VecQ c_v = 0.25 * (kdl.coriolis(s.q, s.qdot + s.v) - kdl.coriolis(s.q, s.qdot - s.v));
    const VecQ expected = kdl.mass_matrix(s.q) * s.a + c_v + kdl.gravity(s.q);
    // Torques are ~1e-2 N m: 1e-15 N m is rounding.
    EXPECT_TRUE(matrices_near(regressor_times_theta(reg, theta, s.q, s.qdot, s.v, s.a), expected, 1e-15));
  }
}

TEST(PhantomOmniRegressor, MdotMinusTwoCIsSkewSymmetric) {
  const OmniModel omni;
  const PhantomOmniRegressor reg;
  const VecP theta = PhantomOmniRegressor::true_parameters(omni.parameters());
  test::RandomStates random(42);
  const VecQ zero = VecQ::Zero(3);
  for (int k = 0; k < 20; ++k) {
    const OmniSample s = omni_sample(omni, random);
    const VecQ g = regressor_times_theta(reg, theta, s.q, s.qdot, zero, zero);
    MatQQ c(3, 3);
    for (int col = 0; col < 3; ++col) c.col(col) = regressor_times_theta(reg, theta, s.q, s.qdot, VecQ::Unit(3, col), zero) - g;
    constexpr double h = 1e-6;
    const MatQQ m_dot = (omni.mass_matrix(s.q + h * s.qdot) - omni.mass_matrix(s.q - h * s.qdot)) / (2 * h);
    const MatQQ n_matrix = m_dot - 2.0 * c;
    EXPECT_TRUE(matrices_near(n_matrix + n_matrix.transpose(), MatQQ::Zero(3, 3), 1e-11));
  }
}

TEST(PhantomOmniRegressor, ThetaIsThePapersEq29ButForTheShoulderGravityTerm) {
  const OmniParameters p;
  const VecP theta = PhantomOmniRegressor::true_parameters(p);
  ASSERT_EQ(theta.size(), 8);
  // Eq. 29 as printed, in its symbols: I2z, I2y -> the upper arm's transverse and axial inertias,
  // I3z, I3y -> the lower arm's axial and transverse ones (the two links' frames differ by the
  // elbow's 90 degrees), I_ix -> pitch, I1z -> the turret.
  const double l1 = p.l1, l2 = p.l2, m2 = p.m2, m3 = p.m3, g = p.gravity;
  const double i2z = p.upper_transverse, i2y = p.upper_axial, i3z = p.lower_axial, i3y = p.lower_transverse;
  VecP printed(8);
  printed << 0.5 * m3 * l1 * l1 + m2 * l1 * l1 / 8 + 0.5 * i2z - 0.5 * i2y,
      -m3 * l2 * l2 / 8 - 0.5 * i3y + 0.5 * i3z,  //
      0.5 * m3 * l1 * l2,
      m2 * l1 * l1 / 8 + m3 * l2 * l2 / 8 + 0.5 * m3 * l1 * l1 + 0.5 * (i2z + i3y + i2y + i3z) + p.turret_inertia,
      m3 * l2 * l2 / 4 + m3 * l1 * l1 + m2 * l1 * l1 / 4 + p.upper_pitch + p.lower_pitch,
      m3 * l2 * l2 / 4 + p.lower_pitch,  //
      0.5 * m3 * g * l2,                 //
      0.5 * m3 * g * l1 + 0.5 * m2 * g * l1;
  EXPECT_TRUE(matrices_near(theta.head(7), printed.head(7), 1e-18));
  // The printed Theta8 = (m2 + m3) g l1 / 2 halves the lower arm's share: the lower arm's whole
  // weight acts at the elbow, l1 from the shoulder, so Theta8 = (m2 / 2 + m3) g l1.
  EXPECT_NEAR(theta[7] - printed[7], 0.5 * m3 * g * l1, 1e-15);
  // And only the derived value balances the arm against KDL's gravity.
  const OmniModel omni(p);
  KdlReference kdl(p);
  VecQ q(3);
  q << 0.0, 0.3, 0.2;
  const VecQ zero = VecQ::Zero(3);
  const PhantomOmniRegressor reg;
  EXPECT_TRUE(matrices_near(regressor_times_theta(reg, theta, q, zero, zero, zero), kdl.gravity(q), 1e-15));
  EXPECT_FALSE(matrices_near(regressor_times_theta(reg, printed, q, zero, zero, zero), kdl.gravity(q), 1e-3));
}

TEST(PhantomOmniRegressor, ParameterLayout) {
  const PhantomOmniRegressor reg;
  EXPECT_EQ(reg.parameter_count(), 8);
  EXPECT_EQ(reg.parameter_name(0), "Theta1");
  EXPECT_EQ(reg.parameter_kind(5), ParameterKind::kInertial);
  EXPECT_EQ(reg.parameter_kind(6), ParameterKind::kGravity);
  EXPECT_EQ(reg.parameter_kind(7), ParameterKind::kGravity);
}

}  // namespace
}  // namespace tasksync
