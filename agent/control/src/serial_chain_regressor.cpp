#include <array>
#include <stdexcept>
#include <string>

#include "tasksync/control/regressor.hpp"
#include "tasksync/plant/spatial.hpp"

namespace tasksync {
namespace {

using spatial::Vec6, spatial::skew;

/// Body i's force as a map of its pi: K(A^r) + 1/2 [V x* K(V^r) + V^r x* K(V)], in closed form
/// instead of the dense 6 x 6 by 6 x 10 products. From I m = (I_o w + h x v, m v + w x h) and
/// a x (b x c) = (b a^T - a.b 1) c, with V = (w; v), V^r = (w_r; v_r), A^r = (alpha; a) and
/// a_0 = a + 1/2 (w x v_r + w_r x v):
///   m:   (0; a_0)
///   h:   (-a_0 x; alpha x + 1/2 (w_r w^T + w w_r^T) - (w.w_r) 1)
///   I_o: (L(alpha) + 1/2 (w x L(w_r) + w_r x L(w)); 0).
/// At V = V^r this is the body regressor of Atkeson, An & Hollerbach (1986).
spatial::InertiaMap body_regressor(const Vec6& velocity, const Vec6& velocity_ref, const Vec6& acceleration_ref) {
  const Eigen::Vector3d w = velocity.head<3>(), v = velocity.tail<3>();
  const Eigen::Vector3d w_r = velocity_ref.head<3>(), v_r = velocity_ref.tail<3>();
  const Eigen::Vector3d alpha = acceleration_ref.head<3>();
  const Eigen::Vector3d a_0 = acceleration_ref.tail<3>() + 0.5 * (w.cross(v_r) + w_r.cross(v));
  spatial::InertiaMap k;
  k.col(0) << Eigen::Vector3d::Zero(), a_0;
  k.block<3, 3>(0, 1) = -skew(a_0);
  k.block<3, 3>(3, 1) = skew(alpha) + 0.5 * (w_r * w.transpose() + w * w_r.transpose()) -
                        w.dot(w_r) * Eigen::Matrix3d::Identity();
  k.block<3, 6>(0, 4) = spatial::rotational_inertia_map(alpha) +
                        0.5 * (skew(w) * spatial::rotational_inertia_map(w_r) + skew(w_r) * spatial::rotational_inertia_map(w));
  k.block<3, 6>(3, 4).setZero();
  return k;
}

}  // namespace

SerialChainRegressor::SerialChainRegressor(SerialChain chain) : chain_(std::move(chain)) {
  if (chain_.dof() < 1 || chain_.dof() > kMaxDof) {
    throw std::invalid_argument("serial chain regressor: expected 1 to " + std::to_string(kMaxDof) + " joints");
  }
}

ParameterKind SerialChainRegressor::parameter_kind(int index) const {
  return index % kParametersPerBody < 4 ? ParameterKind::kGravity : ParameterKind::kInertial;
}

std::string SerialChainRegressor::parameter_name(int index) const {
  static const std::array<const char*, kParametersPerBody> names{"m",   "mcx", "mcy", "mcz", "Ixx",
                                                                  "Ixy", "Ixz", "Iyy", "Iyz", "Izz"};
  return chain_.bodies[index / kParametersPerBody].link_name + "." + names[index % kParametersPerBody];
}

void SerialChainRegressor::compute(const VecQ& q, const VecQ& qdot, const VecQ& v, const VecQ& a,
                                   MatQP& y) const {
  const int n = chain_.dof();
  y.setZero(n, parameter_count());
  // Forward pass in body coordinates. The base frame is at rest; accelerating it by -g puts
  // gravity into every body's A^r (the usual Newton-Euler device).
  Vec6 velocity = Vec6::Zero(), velocity_ref = Vec6::Zero(), acceleration_ref = Vec6::Zero();
  acceleration_ref.tail<3>() = -chain_.gravity;
  // columns[j]: joint j's motion subspace S_j expressed in the current body's frame (j <= i).
  std::array<Vec6, kMaxDof> columns;
  for (int i = 0; i < n; ++i) {
    const ChainBody& body = chain_.bodies[i];
    const spatial::Transform x = spatial::joint_transform(body, q[i]);
    const Vec6 s = spatial::joint_subspace(body);
    velocity = x.motion(velocity) + s * qdot[i];
    velocity_ref = x.motion(velocity_ref) + s * v[i];
    // The Newton-Euler terms quadratic in qdot, polarized into symmetric bilinear ones in (qdot, v):
    // (dJ_i/dt) qdot -> 1/2 [(dJ_i/dt) v + (dJ_i/dv) qdot], whose recursion adds
    // 1/2 (V^r x S qdot_i + V x S v_i); V x* I V -> 1/2 (V x* I V^r + V^r x* I V).
    acceleration_ref = x.motion(acceleration_ref) + s * a[i] +
                       0.5 * (spatial::cross_motion(velocity_ref, s * qdot[i]) + spatial::cross_motion(velocity, s * v[i]));
    for (int j = 0; j < i; ++j) columns[j] = x.motion(columns[j]);
    columns[i] = s;

    const spatial::InertiaMap body_y = body_regressor(velocity, velocity_ref, acceleration_ref);
    // tau_j = sum over bodies i >= j of S_j^T (force of body i, carried back to joint j).
    for (int j = 0; j <= i; ++j) {
      y.block<1, kParametersPerBody>(j, kParametersPerBody * i) = columns[j].transpose() * body_y;
    }
  }
}

}  // namespace tasksync
