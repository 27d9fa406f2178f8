#pragma once
// Linear parametrization of the arm dynamics (paper Property 2, eq. 3):
//   Y(q, qdot, v, a) Theta = M(q) a + C(q, qdot) v + g(q),
// with C in the Christoffel form so that Mdot - 2C is skew-symmetric (Property 3).

#include <string>
#include <vector>

#include "tasksync/plant/omni.hpp"
#include "tasksync/plant/planar_arm.hpp"

namespace tasksync {

/// Which block of Theta a parameter belongs to, so gains such as Gamma^-1 can be set per block.
enum class ParameterKind { kInertial, kGravity };

class Regressor {
 public:
  virtual ~Regressor() = default;
  virtual int dof() const = 0;
  /// Number of parameters p.
  virtual int parameter_count() const = 0;
  virtual ParameterKind parameter_kind(int index) const = 0;
  /// Human-readable name of Theta's entry `index` (for outputs).
  virtual std::string parameter_name(int index) const = 0;
  /// Fills y (n x p). All vectors have size n: q [rad], qdot [rad/s], v [rad/s], a [rad/s^2].
  virtual void compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
                       MatQP& y) const = 0;
};

/// Planar n-link arm in lumped parameters over absolute angles phi = T q (T lower-triangular
/// ones), lc = l/2:
///   D_aa = m_a lc_a^2 + I_a + l_a^2 sum_{k>a} m_k,  G_a = m_a lc_a + l_a sum_{k>a} m_k,
///   D_ab = l_a G_b (a < b),
///   M = T^T [D_ab cos(phi_a - phi_b)] T,  C = T^T [D_ab sin(phi_a - phi_b) phi'_b] T,
///   g = T^T [g G_a cos phi_a].
/// Theta = (D_11..D_nn, D_ab for a < b in row order, G_1..G_n): p = n + n(n-1)/2 + n.
class PlanarArmRegressor final : public Regressor {
 public:
  /// @param dof n >= 1; @param gravity [m/s^2].
  PlanarArmRegressor(int dof, double gravity);

  int dof() const override { return n_; }
  int parameter_count() const override { return n_ + n_ * (n_ - 1) / 2 + n_; }
  ParameterKind parameter_kind(int index) const override;
  std::string parameter_name(int index) const override;
  void compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
               MatQP& y) const override;

  /// The true Theta of a physical arm (for Theta_hat(0) and for tests).
  static VecP true_parameters(const PlanarArmModel& model);

 private:
  int n_;
  double gravity_;
};

/// The Omni of OmniModel in the paper's eight lumped parameters (appendix, eq. 28-29), derived
/// anew by Lagrange from the kinematics (docs/omni.md): with sigma = q2 + q3,
///   M11 = T4 + T1 cos 2q2 + T2 cos 2sigma + T3 (sin(2q2 + q3) + sin q3),
///   M22 = T5 + 2 T3 sin q3,  M23 = T6 + T3 sin q3,  M33 = T6,  M12 = M13 = 0,
///   g = (0, T8 cos q2 + T7 sin sigma, T7 sin sigma),
/// and C from M's Christoffel symbols. Theta_1..6 are inertial [kg m^2], Theta_7..8 gravity [N m].
class PhantomOmniRegressor final : public Regressor {
 public:
  int dof() const override { return 3; }
  int parameter_count() const override { return 8; }
  ParameterKind parameter_kind(int index) const override;
  std::string parameter_name(int index) const override;
  void compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
               MatQP& y) const override;

  /// The true Theta of an Omni (eq. 29 in OmniParameters' terms).
  static VecP true_parameters(const OmniParameters& omni);
};

}  // namespace tasksync
