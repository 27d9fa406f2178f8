#pragma once
// One matrix-compare helper for every test, with an explicit absolute tolerance (STYLE 6).

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <random>
#include <sstream>

#include "tasksync/plant/types.hpp"

namespace tasksync::test {

/// Passes when a and b have the same shape and max |a - b| <= tolerance.
template <typename A, typename B>
::testing::AssertionResult matrices_near(const Eigen::MatrixBase<A>& a, const Eigen::MatrixBase<B>& b,
                                         double tolerance) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) {
    return ::testing::AssertionFailure() << "shape " << a.rows() << "x" << a.cols() << " vs "
                                         << b.rows() << "x" << b.cols();
  }
  const double error = (a.template cast<double>() - b.template cast<double>()).cwiseAbs().maxCoeff();
  if (error <= tolerance) return ::testing::AssertionSuccess();
  std::ostringstream out;
  out << "max |a - b| = " << error << " > " << tolerance << "\na =\n" << a << "\nb =\n" << b;
  return ::testing::AssertionFailure() << out.str();
}

/// Seeded source of random joint-space vectors.
class RandomStates {
 public:
  explicit RandomStates(unsigned seed) : engine_(seed) {}
  VecQ vector(int n, double bound) {
    std::uniform_real_distribution<double> dist(-bound, bound);
    VecQ v(n);
    for (int i = 0; i < n; ++i) v[i] = dist(engine_);
    return v;
  }
  double scalar(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }

 private:
  std::mt19937 engine_;
};

}  // namespace tasksync::test
