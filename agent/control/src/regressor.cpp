#include "tasksync/control/regressor.hpp"

#include <Eigen/Core>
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

namespace {

/// Theta in the class comment's layout from each link's mass, first moment h, inertia J about
/// its joint and length.
VecP lumped_parameters(const VecQ& mass, const VecQ& moment, const VecQ& joint_inertia, const VecQ& length) {
  const int n = static_cast<int>(mass.size());
  VecQ g_lumped(n);
  VecP theta(n + n * (n - 1) / 2 + n);
  double beyond = 0.0;  // sum_{k>a} m_k
  for (int i = n - 1; i >= 0; --i) {
    theta[i] = joint_inertia[i] + length[i] * length[i] * beyond;
    g_lumped[i] = moment[i] + length[i] * beyond;
    beyond += mass[i];
  }
  int k = n;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) theta[k++] = length[i] * g_lumped[j];
  }
  for (int i = 0; i < n; ++i) theta[k + i] = g_lumped[i];
  return theta;
}

}  // namespace

VecP PlanarArmRegressor::true_parameters(const PlanarArmModel& model) {
  const auto& links = model.links();
  const int n = model.dof();
  VecQ mass(n), moment(n), joint_inertia(n), length(n);
  for (int i = 0; i < n; ++i) {
    const double lc = 0.5 * links[i].length;
    mass[i] = links[i].mass;
    moment[i] = links[i].mass * lc;
    joint_inertia[i] = links[i].mass * lc * lc + links[i].inertia;
    length[i] = links[i].length;
  }
  return lumped_parameters(mass, moment, joint_inertia, length);
}

VecP PlanarArmRegressor::parameters_from_chain(const SerialChain& chain) {
  // Rounding of the URDF's own numbers (rpy 0, axes normalized) stays far below this.
  constexpr double kTolerance = 1e-12;
  const int n = chain.dof();
  VecQ mass(n), moment(n), joint_inertia(n), length(n);
  for (int i = 0; i < n; ++i) {
    const ChainBody& body = chain.bodies[i];
    const auto fail = [&](const std::string& what) {
      throw std::invalid_argument("joint '" + body.joint_name + "': " + what + " for the planar lumped form");
    };
    if (body.joint != ChainBody::Joint::kRevolute) fail("expected a revolute joint");
    if (!body.axis.isApprox(Eigen::Vector3d::UnitZ(), kTolerance)) fail("expected the axis +z (0 0 1)");
    if (!body.rotation.isApprox(Eigen::Matrix3d::Identity(), kTolerance)) fail("expected <origin rpy=\"0 0 0\">");
    // Joint 1 may sit anywhere: moving the whole arm changes neither M(q) nor g(q).
    if (i > 0 && (std::abs(body.origin.y()) > kTolerance || std::abs(body.origin.z()) > kTolerance)) {
      fail("expected <origin xyz=\"l 0 0\"> (the joint on its parent link's x axis)");
    }
    const InertialParameters& pi = body.inertia;  // (m, mcx, mcy, mcz, Ixx, Ixy, Ixz, Iyy, Iyz, Izz)
    if (std::abs(pi[2]) > kTolerance) fail("expected the centre of mass on the link's x axis (m c_y = 0)");
    mass[i] = pi[0];
    moment[i] = pi[1];
    joint_inertia[i] = pi[9];
    length[i] = i + 1 < n ? chain.bodies[i + 1].origin.x() : 0.0;
  }
  return lumped_parameters(mass, moment, joint_inertia, length);
}

}  // namespace tasksync

namespace tasksync {

ParameterKind PhantomOmniRegressor::parameter_kind(int index) const {
  return index < 6 ? ParameterKind::kInertial : ParameterKind::kGravity;
}

std::string PhantomOmniRegressor::parameter_name(int index) const {
  return "Theta" + std::to_string(index + 1);
}

void PhantomOmniRegressor::compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
                                   MatQP& y) const {
  using Mat3 = Eigen::Matrix3d;
  using Vec3 = Eigen::Vector3d;
  const double q2 = q[1], q3 = q[2], sigma = q2 + q3;
  const double s3 = std::sin(q3), c3 = std::cos(q3);
  const double c22_3 = std::cos(2.0 * q2 + q3), s_sigma2 = std::sin(2.0 * sigma);
  const Vec3 qd = qdot.head<3>(), vv = v.head<3>(), aa = a.head<3>();
  // Column k is M_k a + C_k v + g_k, where M_k = dM/dTheta_k and C_k comes from its Christoffel
  // symbols: (C v)_i = 1/2 sum_j [qdot_j (dM/dq_j v)_i + v_j (dM/dq_j qdot)_i] - 1/2 qdot^T dM/dq_i v.
  // M depends on q2 and q3 only, so dM/dq1 = 0.
  auto column = [&](const Mat3& m, const Mat3& dm2, const Mat3& dm3) {
    Vec3 out = m * aa + 0.5 * (qd[1] * dm2 + qd[2] * dm3) * vv + 0.5 * (vv[1] * dm2 + vv[2] * dm3) * qd;
    out[1] -= 0.5 * qd.dot(dm2 * vv);
    out[2] -= 0.5 * qd.dot(dm3 * vv);
    return out;
  };
  const Mat3 zero = Mat3::Zero();
  y.setZero(3, 8);
  Mat3 m = zero, d2 = zero, d3 = zero;
  // Theta1: cos 2q2 in M11.
  m(0, 0) = std::cos(2.0 * q2);
  d2(0, 0) = -2.0 * std::sin(2.0 * q2);
  y.col(0) = column(m, d2, zero);
  // Theta2: cos 2sigma in M11.
  m(0, 0) = std::cos(2.0 * sigma);
  d2(0, 0) = d3(0, 0) = -2.0 * s_sigma2;
  y.col(1) = column(m, d2, d3);
  // Theta3: sin(2q2 + q3) + sin q3 in M11, 2 sin q3 in M22, sin q3 in M23 and M32.
  m << std::sin(2.0 * q2 + q3) + s3, 0, 0, 0, 2.0 * s3, s3, 0, s3, 0;
  d2 << 2.0 * c22_3, 0, 0, 0, 0, 0, 0, 0, 0;
  d3 << c22_3 + c3, 0, 0, 0, 2.0 * c3, c3, 0, c3, 0;
  y.col(2) = column(m, d2, d3);
  // Theta4..6 enter M as constants: no velocity terms.
  y(0, 3) = aa[0];
  y(1, 4) = aa[1];
  y(1, 5) = aa[2];
  y(2, 5) = aa[1] + aa[2];
  y(1, 6) = y(2, 6) = std::sin(sigma);  // Theta7 = g m3 l2 / 2
  y(1, 7) = std::cos(q2);               // Theta8 = g l1 (m2 / 2 + m3)
}

VecP PhantomOmniRegressor::true_parameters(const OmniParameters& p) {
  const double l1sq = p.l1 * p.l1, l2sq = p.l2 * p.l2;
  VecP theta(8);
  theta << p.m2 * l1sq / 8 + p.m3 * l1sq / 2 + (p.upper_transverse - p.upper_axial) / 2,
      -p.m3 * l2sq / 8 + (p.lower_axial - p.lower_transverse) / 2,  //
      p.m3 * p.l1 * p.l2 / 2,
      p.turret_inertia + p.m2 * l1sq / 8 + p.m3 * l1sq / 2 + p.m3 * l2sq / 8 +
          (p.upper_axial + p.upper_transverse) / 2 + (p.lower_axial + p.lower_transverse) / 2,
      p.m2 * l1sq / 4 + p.m3 * l1sq + p.m3 * l2sq / 4 + p.upper_pitch + p.lower_pitch,
      p.m3 * l2sq / 4 + p.lower_pitch,  //
      p.gravity * p.m3 * p.l2 / 2,      //
      p.gravity * p.l1 * (p.m2 / 2 + p.m3);
  return theta;
}

}  // namespace tasksync
