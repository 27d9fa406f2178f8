#include "tasksync/control/regressor.hpp"

#include <cmath>
#include <stdexcept>

namespace tasksync {

PlanarArmRegressor::PlanarArmRegressor(int dof, double gravity) : n_(dof), gravity_(gravity) {
  if (n_ < 1 || n_ > kMaxDof) throw std::invalid_argument("planar regressor: bad joint count");
}

ParameterKind PlanarArmRegressor::parameter_kind(int index) const {
  return index < parameter_count() - n_ ? ParameterKind::kInertial : ParameterKind::kGravity;
}

std::string PlanarArmRegressor::parameter_name(int index) const {
  if (index < n_) return "D" + std::to_string(index + 1) + std::to_string(index + 1);
  int k = n_;
  for (int a = 0; a < n_; ++a) {
    for (int b = a + 1; b < n_; ++b, ++k) {
      if (k == index) return "D" + std::to_string(a + 1) + std::to_string(b + 1);
    }
  }
  return "G" + std::to_string(index - k + 1);
}

void PlanarArmRegressor::compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
                                 MatQP& y) const {
  const int n = n_;
  // Absolute angles and the absolute-coordinate images of qdot, v, a (x_phi = T x).
  VecQ phi(n), phi_dot(n), v_phi(n), a_phi(n);
  double s_phi = 0, s_phi_dot = 0, s_v = 0, s_a = 0;
  for (int i = 0; i < n; ++i) {
    phi[i] = (s_phi += q[i]);
    phi_dot[i] = (s_phi_dot += qdot[i]);
    v_phi[i] = (s_v += v[i]);
    a_phi[i] = (s_a += a[i]);
  }
  // Row a of Y_phi collects d/dTheta of (M_phi a_phi + C_phi v_phi + g_phi)_a.
  MatQP y_phi = MatQP::Zero(n, parameter_count());
  for (int i = 0; i < n; ++i) y_phi(i, i) = a_phi[i];
  int col = n;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j, ++col) {
      const double c = std::cos(phi[i] - phi[j]);
      const double s = std::sin(phi[i] - phi[j]);
      y_phi(i, col) = c * a_phi[j] + s * phi_dot[j] * v_phi[j];
      y_phi(j, col) = c * a_phi[i] - s * phi_dot[i] * v_phi[i];
    }
  }
  for (int i = 0; i < n; ++i) y_phi(i, col + i) = gravity_ * std::cos(phi[i]);
  // Y = T^T Y_phi: row c is the sum of rows a >= c.
  y.resize(n, parameter_count());
  y.row(n - 1) = y_phi.row(n - 1);
  for (int i = n - 2; i >= 0; --i) y.row(i) = y.row(i + 1) + y_phi.row(i);
}

VecP PlanarArmRegressor::true_parameters(const PlanarArmModel& model) {
  const auto& links = model.links();
  const int n = model.dof();
  VecQ g_lumped(n), mass_beyond(n);
  double beyond = 0.0;
  for (int i = n - 1; i >= 0; --i) {
    mass_beyond[i] = beyond;
    beyond += links[i].mass;
  }
  VecP theta(n + n * (n - 1) / 2 + n);
  for (int i = 0; i < n; ++i) {
    const double l = links[i].length, lc = 0.5 * l;
    theta[i] = links[i].mass * lc * lc + links[i].inertia + l * l * mass_beyond[i];
    g_lumped[i] = links[i].mass * lc + l * mass_beyond[i];
  }
  int k = n;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) theta[k++] = links[i].length * g_lumped[j];
  }
  for (int i = 0; i < n; ++i) theta[k + i] = g_lumped[i];
  return theta;
}

}  // namespace tasksync
