#pragma once
// Linear parametrization of the arm dynamics (paper Property 2, eq. 3):
//   Y(q, qdot, v, a) Theta = M(q) a + C(q, qdot) v + g(q),
// with C in the Christoffel form so that Mdot - 2C is skew-symmetric (Property 3).

#include <string>
#include <vector>

#include "tasksync/plant/omni.hpp"
#include "tasksync/plant/planar_arm.hpp"
#include "tasksync/plant/serial_chain.hpp"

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
/// ones). With link a's mass m_a, first moment h_a = m_a c_a (c_a its centre of mass along the
/// link from joint a) and inertia J_a about joint a (for a PlanarArmModel c = l/2 and
/// J = m lc^2 + I):
///   D_aa = J_a + l_a^2 sum_{k>a} m_k,  G_a = h_a + l_a sum_{k>a} m_k,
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
  /// Theta of a serial chain that is a planar arm in this form: Theta = P Theta_std, linear in the
  /// chain's standard parameters (SerialChain::parameters()) through m, m c_x and I_zz only, with
  /// l_a the x offset of joint a+1 (the last length never enters the dynamics). rank P = 2n < p:
  /// a rigid chain keeps D_ab = l_a G_b, which this form leaves free (docs/robots.md).
  /// @throws std::invalid_argument naming the joint where the chain is not such an arm: every
  /// joint revolute about +z with no rotation, joints 2..n at (l, 0, 0) in their parent's frame,
  /// and m c_y = 0 on every body (those columns of the dynamics lie outside this form's span).
  /// Gravity is the constructor's: the chain's must be (0, -g, 0).
  static VecP parameters_from_chain(const SerialChain& chain);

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

/// Any serial chain of revolute and prismatic joints in the bodies' standard inertial parameters:
/// Theta = (pi_1, ..., pi_n), pi_i = (m, m c, I about the body origin) as in SerialChain, p = 10 n.
/// Not reduced to base parameters: Theta keeps its physical meaning (and Theta_hat(0) = 0.8 Theta
/// means 0.8 of every mass, moment and inertia); the unidentifiable directions only drift in the
/// null space of Y, where they do not change the torque.
///
/// Computed by a Newton-Euler recursion over the body frames, the regressor form of Niemeyer &
/// Slotine ("Performance in adaptive manipulator control", IJRR 10(2), 1991): body i contributes
/// K(A_i^r) pi_i + 1/2 [V_i x* K(V_i^r) + V_i^r x* K(V_i)] pi_i, where I m = K(m) pi, V_i is the
/// body velocity from qdot, V_i^r that from v, and A_i^r = J_i a + 1/2 [(dJ_i/dt) v + (dJ_i/dv) qdot]
/// - g (the recursion adds 1/2 (V^r x S qdot_i + V x S v_i) per joint). The v/qdot split is the
/// polarization of the Newton-Euler quadratic terms: symmetric bilinear in (qdot, v) and equal to
/// C(q, qdot) qdot at v = qdot, so it is the Christoffel C (Mdot - 2C skew); the plain split
/// (dJ/dt) v + V x* I V^r is not. Echeandia & Wensing (ASME J. Comput. Nonlinear Dyn. 16(9),
/// 2021) give the same C as a body-level B(I, v).
class SerialChainRegressor final : public Regressor {
 public:
  /// @throws std::invalid_argument if the chain has no joint or more than kMaxDof.
  explicit SerialChainRegressor(SerialChain chain);

  int dof() const override { return chain_.dof(); }
  int parameter_count() const override { return kParametersPerBody * chain_.dof(); }
  /// m and m c set g(q): gravity; the rotational inertia: inertial.
  ParameterKind parameter_kind(int index) const override;
  /// "<link>.m", "<link>.mcx", ..., "<link>.Izz".
  std::string parameter_name(int index) const override;
  void compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
               MatQP& y) const override;

 private:
  SerialChain chain_;
};

}  // namespace tasksync
