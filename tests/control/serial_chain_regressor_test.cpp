// The generic serial-chain regressor: Y Theta against KDL's M a + C v + g (C by polarization of
// KDL's Coriolis term, so only the Christoffel C passes), skew-symmetry of Mdot - 2C, and the
// hand-derived regressors of the Omni and Table I's arms.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <functional>

#include "eigen_compare.hpp"
#include "tasksync/control/regressor.hpp"
#include "tasksync/plant/kdl_reference.hpp"
#include "tasksync/plant/urdf_arm.hpp"
#include "urdf_files.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

VecQ y_theta(const Regressor& regressor, const VecP& theta, const VecQ& q, const VecQ& qdot, const VecQ& v,
             const VecQ& a) {
  MatQP y;
  regressor.compute(q, qdot, v, a, y);
  return y * theta;
}

KdlReference kdl_of(const UrdfChain& loaded) {
  const Eigen::Vector3d& g = loaded.chain.gravity;
  return KdlReference(loaded.kdl, KDL::Vector(g.x(), g.y(), g.z()));
}

struct Case {
  const char* name;
  UrdfChain (*load)();
};

const Case kCases[] = {
    {"mixed_chain", [] { return test::load_mixed_chain(); }},
    {"omni", [] { return test::load_robot("phantom-omni.urdf", "base", "gimbal", {0, -9.8, 0}); }},
    {"table1_agent1", [] { return test::load_table1(1); }},
    {"puma560", [] { return test::load_robot("puma560.urdf", "base", "tool", {0, 0, -9.81}); }},
    {"panda", [] { return test::load_robot("panda.urdf", "base", "tool", {0, 0, -9.81}); }},
};

/// One chain, its regressor, true Theta and KDL reference.
class SerialChainRegressorTest : public ::testing::TestWithParam<Case> {
 protected:
  const UrdfChain loaded = GetParam().load();
  const SerialChainRegressor regressor{loaded.chain};
  const VecP theta = loaded.chain.parameters();
  KdlReference kdl = kdl_of(loaded);
  const int n = loaded.chain.dof();
};

TEST_P(SerialChainRegressorTest, MatchesKdlWithTheChristoffelC) {
  test::RandomStates random(51);
  for (int k = 0; k < 100; ++k) {
    const VecQ q = random.vector(n, 2.0), qdot = random.vector(n, 3.0), v = random.vector(n, 3.0),
               a = random.vector(n, 10.0);
    // KDL gives c(x) = C(q, x) x; the Christoffel C is symmetric bilinear in (qdot, v), so
    // C(q, qdot) v = (c(qdot + v) - c(qdot - v)) / 4.
    const VecQ c_v = 0.25 * (kdl.coriolis(q, qdot + v) - kdl.coriolis(q, qdot - v));
    const VecQ expected = kdl.mass_matrix(q) * a + c_v + kdl.gravity(q);
    EXPECT_TRUE(matrices_near(y_theta(regressor, theta, q, qdot, v, a), expected,
                              1e-9 * expected.lpNorm<Eigen::Infinity>()));
  }
}

TEST_P(SerialChainRegressorTest, MdotMinusTwoCIsSkewSymmetric) {
  test::RandomStates random(52);
  for (int k = 0; k < 20; ++k) {
    const VecQ q = random.vector(n, 2.0), qdot = random.vector(n, 3.0), zero = VecQ::Zero(n);
    // C(q, qdot) column by column: C e_c = Y(q, qdot, e_c, 0) Theta - g.
    const VecQ g = y_theta(regressor, theta, q, qdot, zero, zero);
    MatQQ c(n, n);
    for (int col = 0; col < n; ++col) c.col(col) = y_theta(regressor, theta, q, qdot, VecQ::Unit(n, col), zero) - g;
    // Mdot by central differences, h = 1e-6: truncation ~ h^2 |M'''| |qdot|^3 ~ 1e-11 |M|, rounding
    // ~ 1e-16 |M| / h = 1e-10 |M|; the bound 1e-7 |M| leaves room and still fails for any
    // non-Christoffel C, whose Mdot - 2C has a symmetric part of order |M| |qdot|.
    constexpr double h = 1e-6;
    const MatQQ m = kdl.mass_matrix(q);
    const MatQQ m_dot = (kdl.mass_matrix(q + h * qdot) - kdl.mass_matrix(q - h * qdot)) / (2 * h);
    const MatQQ skew_candidate = m_dot - 2.0 * c;
    EXPECT_TRUE(matrices_near(skew_candidate + skew_candidate.transpose(), MatQQ::Zero(n, n),
                              1e-7 * m.lpNorm<Eigen::Infinity>()));
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, SerialChainRegressorTest, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(SerialChainRegressor, OmniEqualsTheHandDerivedRegressor) {
  const UrdfChain loaded = test::load_robot("phantom-omni.urdf", "base", "gimbal", {0, -9.8, 0});
  const SerialChainRegressor generic(loaded.chain);
  const PhantomOmniRegressor omni;
  const VecP theta_omni = PhantomOmniRegressor::true_parameters(OmniParameters{});
  test::RandomStates random(53);
  for (int k = 0; k < 50; ++k) {
    const VecQ q = random.vector(3, 1.0), qdot = random.vector(3, 3.0), v = random.vector(3, 3.0),
               a = random.vector(3, 10.0);
    const VecQ expected = y_theta(omni, theta_omni, q, qdot, v, a);
    EXPECT_TRUE(matrices_near(y_theta(generic, loaded.chain.parameters(), q, qdot, v, a), expected,
                              1e-12 * expected.lpNorm<Eigen::Infinity>()));
  }
}

TEST(SerialChainRegressor, TableOneEqualsThePlanarRegressorAtEveryScaleOfTheta) {
  test::RandomStates random(54);
  const std::vector<std::vector<PlanarLink>> table1 = test::table1_links();
  for (size_t agent = 0; agent < table1.size(); ++agent) {
    const PlanarArmModel planar(table1[agent]);
    const UrdfChain loaded = test::load_table1(static_cast<int>(agent) + 1);
    const SerialChainRegressor generic(loaded.chain);
    const PlanarArmRegressor lumped(planar.dof(), planar.gravity());
    const int n = planar.dof();
    // Both Thetas are linear in the links' masses, moments and inertias: 0.8 of one is 0.8 of the other.
    for (double scale : {1.0, 0.8}) {
      const VecQ q = random.vector(n, M_PI), qdot = random.vector(n, 3.0), v = random.vector(n, 3.0),
                 a = random.vector(n, 10.0);
      const VecQ expected = y_theta(lumped, scale * PlanarArmRegressor::true_parameters(planar), q, qdot, v, a);
      EXPECT_TRUE(matrices_near(y_theta(generic, scale * loaded.chain.parameters(), q, qdot, v, a), expected,
                                1e-12 * expected.lpNorm<Eigen::Infinity>()));
    }
  }
}

/// P of Theta_lumped = P Theta_std, column by column: parameters_from_chain of the chain whose only
/// inertial parameter is a 1 in that column. Only m, m c_x and I_zz have columns (the others are
/// zero, or rejected for m c_y).
Eigen::MatrixXd lumped_map(const SerialChain& chain) {
  const int n = chain.dof();
  Eigen::MatrixXd p = Eigen::MatrixXd::Zero(2 * n + n * (n - 1) / 2, kParametersPerBody * n);
  for (int body = 0; body < n; ++body) {
    for (int entry : {0, 1, 9}) {
      SerialChain unit = chain;
      for (ChainBody& b : unit.bodies) b.inertia.setZero();
      unit.bodies[body].inertia[entry] = 1.0;
      p.col(kParametersPerBody * body + entry) = PlanarArmRegressor::parameters_from_chain(unit);
    }
  }
  return p;
}

TEST(SerialChainRegressor, TableOneIsThePlanarRegressorThroughTheLumpedMap) {
  test::RandomStates random(55);
  const std::vector<std::vector<PlanarLink>> table1 = test::table1_links();
  for (size_t agent = 0; agent < table1.size(); ++agent) {
    const PlanarArmModel planar(table1[agent]);
    const SerialChain chain = test::load_table1(static_cast<int>(agent) + 1).chain;
    const SerialChainRegressor generic(chain);
    const PlanarArmRegressor lumped(planar.dof(), planar.gravity());
    const int n = planar.dof();
    const Eigen::MatrixXd p = lumped_map(chain);
    // The URDF's inertials give the planar arm's Theta (Table I's numbers reach both by different routes).
    const VecP theta = PlanarArmRegressor::true_parameters(planar);
    EXPECT_TRUE(matrices_near(PlanarArmRegressor::parameters_from_chain(chain), theta, 1e-14 * theta.lpNorm<Eigen::Infinity>()));
    EXPECT_TRUE(matrices_near(p * chain.parameters(), theta, 1e-14 * theta.lpNorm<Eigen::Infinity>()));
    for (int k = 0; k < 20; ++k) {
      const VecQ q = random.vector(n, M_PI), qdot = random.vector(n, 3.0), v = random.vector(n, 3.0),
                 a = random.vector(n, 10.0);
      MatQP y_std, y_lumped;
      generic.compute(q, qdot, v, a, y_std);
      lumped.compute(q, qdot, v, a, y_lumped);
      const Eigen::MatrixXd through_p = y_lumped * p;
      const double scale = y_std.lpNorm<Eigen::Infinity>();
      for (int col = 0; col < y_std.cols(); ++col) {
        const int entry = col % kParametersPerBody;
        if (entry == 2) {
          // m c_y moves the torque, outside the lumped span: why parameters_from_chain rejects it.
          EXPECT_GT(y_std.col(col).norm(), 1e-3 * scale) << "agent " << agent + 1 << " column " << col;
        } else {
          // m, m c_x, I_zz through P; m c_z and the other moments act on nothing in planar motion.
          EXPECT_TRUE(matrices_near(y_std.col(col), through_p.col(col), 1e-12 * scale))
              << "agent " << agent + 1 << " column " << generic.parameter_name(col);
        }
      }
    }
  }
}

TEST(SerialChainRegressor, TableOneLumpedParametersExceedTheRigidArmsRank) {
  // The documented reason the generic run cannot equal paper-sim-delay25 (docs/robots.md): every
  // one of the p lumped directions acts on the torque (stacked Y_lumped has rank p), but the
  // standard parameters reach only rank P = 2n of them; a rigid chain keeps D_ab = l_a G_b.
  test::RandomStates random(56);
  for (int agent = 1; agent <= 4; ++agent) {
    const SerialChain chain = test::load_table1(agent).chain;
    const int n = chain.dof();
    const PlanarArmRegressor lumped(n, 9.8);
    const int p = lumped.parameter_count();
    const Eigen::MatrixXd map = lumped_map(chain);
    EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(map).rank(), 2 * n) << "agent " << agent;
    EXPECT_LT(2 * n, p);
    constexpr int kStates = 10;
    Eigen::MatrixXd stacked(kStates * n, p);
    for (int k = 0; k < kStates; ++k) {
      MatQP y;
      lumped.compute(random.vector(n, M_PI), random.vector(n, 3.0), random.vector(n, 3.0), random.vector(n, 10.0), y);
      stacked.middleRows(k * n, n) = y;
    }
    EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(stacked).rank(), p) << "agent " << agent;
  }
}

TEST(SerialChainRegressor, LumpedParametersRejectAChainThatIsNoPlanarArm) {
  const SerialChain table1 = test::load_table1(1).chain;
  const auto expect_rejected = [&](const std::function<void(SerialChain&)>& change, const std::string& fragment) {
    SerialChain chain = table1;
    change(chain);
    try {
      PlanarArmRegressor::parameters_from_chain(chain);
      ADD_FAILURE() << "accepted: " << fragment;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("joint '" + chain.bodies[1].joint_name + "'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  expect_rejected([](SerialChain& c) { c.bodies[1].joint = ChainBody::Joint::kPrismatic; }, "revolute");
  expect_rejected([](SerialChain& c) { c.bodies[1].axis = Eigen::Vector3d(0, 0, -1); }, "axis +z");
  expect_rejected([](SerialChain& c) { c.bodies[1].rotation = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix(); },
                  "rpy");
  expect_rejected([](SerialChain& c) { c.bodies[1].origin.y() = 0.01; }, "xyz");
  expect_rejected([](SerialChain& c) { c.bodies[1].inertia[2] = 0.01; }, "m c_y = 0");
  // Moving the whole arm is fine: joint 1 may sit anywhere.
  SerialChain moved = table1;
  moved.bodies[0].origin = Eigen::Vector3d(0.3, -0.2, 0.5);
  EXPECT_EQ(PlanarArmRegressor::parameters_from_chain(moved), PlanarArmRegressor::parameters_from_chain(table1));
}

TEST(SerialChainRegressor, ParameterLayout) {
  const SerialChainRegressor regressor(test::load_mixed_chain().chain);
  EXPECT_EQ(regressor.parameter_count(), 40);
  EXPECT_EQ(regressor.parameter_name(0), "l1.m");
  EXPECT_EQ(regressor.parameter_name(13), "l2.mcz");
  EXPECT_EQ(regressor.parameter_name(39), "l4.Izz");
  EXPECT_EQ(regressor.parameter_kind(3), ParameterKind::kGravity);
  EXPECT_EQ(regressor.parameter_kind(4), ParameterKind::kInertial);
}

}  // namespace
}  // namespace tasksync
