// The desired trajectory Xd(t): derivatives against finite differences, the paper's two paths in
// their own closed forms (Section V), and the period.

#include "tasksync/control/trajectory.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "eigen_compare.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

/// Three axes with different rates and phases, so that no axis can stand in for another.
SinusoidTrajectory three_axes() {
  return {Eigen::Vector3d(0.4, -0.2, 1.5), Eigen::Vector3d(0.7, 0.05, -0.3), Eigen::Vector3d(0.5, 3.0, 1.7),
          Eigen::Vector3d(0.3, -1.0, 2.5)};
}

TEST(SinusoidTrajectory, DerivativesMatchFiniteDifferences) {
  const SinusoidTrajectory path = three_axes();
  test::RandomStates random(5);
  constexpr double h = 1e-5;
  for (int k = 0; k < 50; ++k) {
    const double t = random.scalar(-20.0, 20.0);
    const TrajectorySample s = path.at(t);
    const TrajectorySample plus = path.at(t + h), minus = path.at(t - h);
    EXPECT_TRUE(matrices_near(s.xdot, (plus.x - minus.x) / (2 * h), 1e-8));
    EXPECT_TRUE(matrices_near(s.xddot, (plus.xdot - minus.xdot) / (2 * h), 1e-8));
    // Second difference of X alone, so that xddot is not only consistent with xdot.
    EXPECT_TRUE(matrices_near(s.xddot, (plus.x - 2.0 * s.x + minus.x) / (h * h), 1e-4));
  }
}

// Paper, Section V.A: X(t) = 1.2 + 0.5 sin t, Y(t) = 1 + 0.3 cos t (phase pi/2 on Y).
TEST(SinusoidTrajectory, PaperSimulationPathIsItsEllipse) {
  const SinusoidTrajectory path{Eigen::Vector2d(1.2, 1.0), Eigen::Vector2d(0.5, 0.3), Eigen::Vector2d(1.0, 1.0),
                                Eigen::Vector2d(0.0, M_PI / 2)};
  ASSERT_EQ(path.dim(), 2);
  for (double t = 0.0; t < 7.0; t += 0.25) {
    const TrajectorySample s = path.at(t);
    ASSERT_EQ(s.x.size(), 2);
    EXPECT_TRUE(matrices_near(s.x, Eigen::Vector2d(1.2 + 0.5 * std::sin(t), 1.0 + 0.3 * std::cos(t)), 1e-14));
    EXPECT_TRUE(matrices_near(s.xdot, Eigen::Vector2d(0.5 * std::cos(t), -0.3 * std::sin(t)), 1e-14));
    EXPECT_TRUE(matrices_near(s.xddot, Eigen::Vector2d(-0.5 * std::sin(t), -0.3 * std::cos(t)), 1e-14));
    const double ex = (s.x[0] - 1.2) / 0.5, ey = (s.x[1] - 1.0) / 0.3;
    EXPECT_NEAR(ex * ex + ey * ey, 1.0, 1e-12);
  }
}

// Paper, Section V.B (mm there, m here): X = 0.06 sin(0.2 pi t), Y = 0.15 + 0.04 cos(0.2 pi t),
// Z = 0.08 fixed; the Z axis has zero amplitude and so zero derivatives.
TEST(SinusoidTrajectory, PaperExperimentPathIsItsCircleInTheYPlane) {
  const double w = 0.2 * M_PI;
  const SinusoidTrajectory path{Eigen::Vector3d(0.0, 0.15, 0.08), Eigen::Vector3d(0.06, 0.04, 0.0),
                                Eigen::Vector3d(w, w, 0.0), Eigen::Vector3d(0.0, M_PI / 2, 0.0)};
  for (double t = 0.0; t < 12.0; t += 0.5) {
    const TrajectorySample s = path.at(t);
    EXPECT_TRUE(matrices_near(s.x, Eigen::Vector3d(0.06 * std::sin(w * t), 0.15 + 0.04 * std::cos(w * t), 0.08),
                              1e-14));
    EXPECT_EQ(s.xdot[2], 0.0);
    EXPECT_EQ(s.xddot[2], 0.0);
    // Speed of an ellipse traced at rate w: w sqrt(a^2 cos^2 + b^2 sin^2).
    EXPECT_NEAR(s.xdot.norm(), w * std::hypot(0.06 * std::cos(w * t), 0.04 * std::sin(w * t)), 1e-14);
  }
}

// Each axis solves x'' = -omega^2 (x - offset) and repeats with period 2 pi / omega.
TEST(SinusoidTrajectory, EachAxisIsAHarmonicOscillatorWithItsPeriod) {
  const SinusoidTrajectory path = three_axes();
  for (double t : {-3.0, 0.0, 0.7, 11.0}) {
    const TrajectorySample s = path.at(t);
    for (int k = 0; k < path.dim(); ++k) {
      const double w = path.omega[k];
      EXPECT_NEAR(s.xddot[k], -w * w * (s.x[k] - path.offset[k]), 1e-13) << "axis " << k;
      const TrajectorySample later = path.at(t + 2 * M_PI / w);
      EXPECT_NEAR(later.x[k], s.x[k], 1e-12) << "axis " << k;
      EXPECT_NEAR(later.xdot[k], s.xdot[k], 1e-12) << "axis " << k;
      // Half a period later the axis is mirrored about its offset.
      const TrajectorySample half = path.at(t + M_PI / w);
      EXPECT_NEAR(half.x[k] - path.offset[k], -(s.x[k] - path.offset[k]), 1e-12) << "axis " << k;
    }
    // Amplitude bound and energy: (x - c)^2 + (x'/w)^2 = a^2.
    for (int k = 0; k < path.dim(); ++k) {
      const double d = s.x[k] - path.offset[k], v = s.xdot[k] / path.omega[k];
      EXPECT_NEAR(d * d + v * v, path.amplitude[k] * path.amplitude[k], 1e-13) << "axis " << k;
    }
  }
}

TEST(SinusoidTrajectory, SampleSizesFollowTheOffset) {
  const SinusoidTrajectory one_axis{VecX::Constant(1, 2.0), VecX::Constant(1, 1.0), VecX::Constant(1, 1.0),
                                    VecX::Zero(1)};
  EXPECT_EQ(one_axis.dim(), 1);
  const TrajectorySample s = one_axis.at(M_PI / 2);
  EXPECT_EQ(s.x.size(), 1);
  EXPECT_EQ(s.xdot.size(), 1);
  EXPECT_EQ(s.xddot.size(), 1);
  EXPECT_NEAR(s.x[0], 3.0, 1e-14);
  EXPECT_EQ(three_axes().at(0.0).xddot.size(), 3);
}

}  // namespace
}  // namespace tasksync
