#pragma once
// Spatial vectors in Featherstone's convention (Rigid Body Dynamics Algorithms, 2008, ch. 2):
// motion m = (angular; linear), force f = (moment; force), both in a body's frame about its
// origin. The serial chain's forward dynamics (urdf_arm.cpp) and its regressor
// (serial_chain_regressor.cpp) share these.

#include <Eigen/Core>
#include <Eigen/Geometry>  // cross

#include "tasksync/plant/serial_chain.hpp"

namespace tasksync::spatial {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
/// A 6 x 10 map from the InertialParameters pi to a spatial force, such as K(m) with I m = K(m) pi.
using InertiaMap = Eigen::Matrix<double, 6, kParametersPerBody>;

inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

/// Transform from a parent frame to a child frame whose axes are `e`^T and whose origin is `r`
/// (parent coordinates): motion X m = (E w, E (v - r x w)); force X^T f back to the parent.
struct Transform {
  Eigen::Matrix3d e;
  Eigen::Vector3d r;
  Vec6 motion(const Vec6& m) const {
    Vec6 out;
    out.head<3>() = e * m.head<3>();
    out.tail<3>() = e * (m.tail<3>() - r.cross(m.head<3>()));
    return out;
  }
  Vec6 force_to_parent(const Vec6& f) const {
    Vec6 out;
    out.tail<3>() = e.transpose() * f.tail<3>();
    out.head<3>() = e.transpose() * f.head<3>() + r.cross(out.tail<3>());
    return out;
  }
  /// X^T I X: a spatial inertia I = [A B; B^T C] of the child frame in the parent frame. With
  /// X = diag(E, E) [1 0; -r x 1], in 3 x 3 blocks (Featherstone 2008, sec. 2.16): rotate,
  /// A' = E^T A E etc., then shift the origin by r:
  /// [A' + r x B'^T - B' r x - r x C' r x, B' + r x C'; (B' + r x C')^T, C'].
  Mat6 inertia_to_parent(const Mat6& inertia) const {
    const Eigen::Matrix3d et = e.transpose(), r_cross = skew(r);
    const Eigen::Matrix3d a = et * inertia.topLeftCorner<3, 3>() * e;
    const Eigen::Matrix3d b = et * inertia.topRightCorner<3, 3>() * e;
    const Eigen::Matrix3d c = et * inertia.bottomRightCorner<3, 3>() * e;
    const Eigen::Matrix3d r_c = r_cross * c, r_bt = r_cross * b.transpose();
    Mat6 out;
    out.topLeftCorner<3, 3>() = a + r_bt + r_bt.transpose() - r_c * r_cross;
    out.topRightCorner<3, 3>() = b + r_c;
    out.bottomLeftCorner<3, 3>() = out.topRightCorner<3, 3>().transpose();
    out.bottomRightCorner<3, 3>() = c;
    return out;
  }
};

/// Body i's frame seen from its parent's at joint value q.
inline Transform joint_transform(const ChainBody& body, double q) {
  Eigen::Matrix3d rotation;
  Transform x;
  body_transform(body, q, rotation, x.r);
  x.e = rotation.transpose();
  return x;
}

/// The joint's motion subspace S in the body frame: (axis; 0) revolute, (0; axis) prismatic.
inline Vec6 joint_subspace(const ChainBody& body) {
  Vec6 s = Vec6::Zero();
  (body.joint == ChainBody::Joint::kRevolute ? s.head<3>() : s.tail<3>()) = body.axis;
  return s;
}

/// m1 x m2.
inline Vec6 cross_motion(const Vec6& m1, const Vec6& m2) {
  Vec6 out;
  out.head<3>() = m1.head<3>().cross(m2.head<3>());
  out.tail<3>() = m1.head<3>().cross(m2.tail<3>()) + m1.tail<3>().cross(m2.head<3>());
  return out;
}

/// m x* f = (w x n + v x f_lin, w x f_lin) for m = (w; v), f = (n; f_lin).
inline Vec6 cross_force(const Vec6& m, const Vec6& f) {
  Vec6 out;
  out.head<3>() = m.head<3>().cross(f.head<3>()) + m.tail<3>().cross(f.tail<3>());
  out.tail<3>() = m.head<3>().cross(f.tail<3>());
  return out;
}

/// L(w), the 3 x 6 map with I_o w = L(w) (I_xx, I_xy, I_xz, I_yy, I_yz, I_zz) for
/// I_o = [xx xy xz; xy yy yz; xz yz zz] (pi's last six entries, in pi's order).
inline Eigen::Matrix<double, 3, 6> rotational_inertia_map(const Eigen::Vector3d& w) {
  Eigen::Matrix<double, 3, 6> l;
  l << w.x(), w.y(), w.z(), 0, 0, 0,  //
      0, w.x(), 0, w.y(), w.z(), 0,   //
      0, 0, w.x(), 0, w.y(), w.z();
  return l;
}

/// The 6 x 6 spatial inertia [I_o, h x; (h x)^T, m 1] of pi.
inline Mat6 inertia_matrix(const InertialParameters& pi) {
  Mat6 out;
  out.topLeftCorner<3, 3>() << pi[4], pi[5], pi[6], pi[5], pi[7], pi[8], pi[6], pi[8], pi[9];
  const Eigen::Matrix3d h = skew(pi.segment<3>(1));
  out.topRightCorner<3, 3>() = h;
  out.bottomLeftCorner<3, 3>() = h.transpose();
  out.bottomRightCorner<3, 3>() = pi[0] * Eigen::Matrix3d::Identity();
  return out;
}

}  // namespace tasksync::spatial
