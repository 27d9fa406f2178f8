// The RK4 plant: energy conservation without input, and fourth-order convergence.

#include "tasksync/plant/arm_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "arms.hpp"
#include "eigen_compare.hpp"

namespace tasksync {
namespace {

/// Total energy 1/2 qdot^T M qdot + sum_k m_k g y_k, the heights y_k of the centres of mass
/// computed here from the link geometry.
double total_energy(const PlanarArmModel& arm, const ArmState& s) {
  double potential = 0.0, y_joint = 0.0, phi = 0.0;
  for (int k = 0; k < arm.dof(); ++k) {
    const PlanarLink& link = arm.links()[k];
    phi += s.q[k];
    potential += link.mass * arm.gravity() * (y_joint + 0.5 * link.length * std::sin(phi));
    y_joint += link.length * std::sin(phi);
  }
  return 0.5 * s.qdot.dot(arm.mass_matrix(s.q) * s.qdot) + potential;
}

TEST(ArmPlant, ConservesEnergyWithoutInput) {
  const PlanarArmModel arm = test::table1_agent1();
  ArmPlant plant(arm);
  ArmState state{VecQ(3), VecQ(3)};
  state.q << 0.8, 1.2, 0.4;
  state.qdot << 0.5, -1.0, 2.0;
  const double e0 = total_energy(arm, state);
  const VecQ u = VecQ::Zero(3);
  for (int k = 0; k < 2000; ++k) plant.advance(state, u, 1e-3);  // 2 s of free swinging
  EXPECT_NEAR(total_energy(arm, state), e0, 1e-6 * std::abs(e0));
  EXPECT_GT(state.qdot.norm(), 0.1);  // it did move
}

TEST(ArmPlant, ConvergesWithFourthOrder) {
  const PlanarArmModel arm = test::table1_agent2();
  ArmState start{VecQ(2), VecQ(2)};
  start.q << 0.5, 0.8;
  start.qdot << 1.0, -2.0;
  VecQ u(2);
  u << 3.0, -1.0;
  auto run = [&](int substeps) {
    ArmPlant plant(arm, substeps);
    ArmState s = start;
    for (int k = 0; k < 100; ++k) plant.advance(s, u, 0.02);
    return s;
  };
  const ArmState reference = run(64);
  const double e1 = (run(1).q - reference.q).norm();
  const double e2 = (run(2).q - reference.q).norm();
  const double order = std::log2(e1 / e2);
  EXPECT_NEAR(order, 4.0, 0.5) << "errors " << e1 << " and " << e2;
}

TEST(ArmPlant, RejectsNonPositiveSubsteps) {
  const PlanarArmModel arm = test::table1_agent2();
  EXPECT_THROW(ArmPlant(arm, 0), std::invalid_argument);
}

}  // namespace
}  // namespace tasksync
