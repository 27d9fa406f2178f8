#include "tasksync/plant/urdf_arm.hpp"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <random>
#include <cassert>
#include <stdexcept>

#include "tasksync/plant/kdl_reference.hpp"
#include "tasksync/plant/spatial.hpp"

namespace tasksync {
namespace {

using Eigen::Vector3d;
using Vec3Array = std::array<Vector3d, kMaxDof>;

/// Joint axes, the tip Jacobian's columns and, with rates, their time derivatives, all in the root
/// frame: J_i = z_i x (p_tip - o_i) (revolute) or z_i (prismatic).
struct AxisKinematics {
  Vec3Array axis, axis_rate;  ///< z_i, dz_i/dt = omega_i x z_i
  Vec3Array column, column_rate;
  Vec3Array origin;  ///< o_i, body i's frame origin
  Vector3d tip, tip_velocity;
};

bool revolute(const SerialChain& chain, int i) { return chain.bodies[i].joint == ChainBody::Joint::kRevolute; }

void axis_kinematics(const SerialChain& chain, const VecQ& q, const VecQ* qdot, AxisKinematics& k) {
  const int n = chain.dof();
  ChainPoses poses;
  chain_poses(chain, q, poses);
  k.tip = poses.tip;
  k.origin = poses.origin;
  for (int i = 0; i < n; ++i) {
    k.axis[i] = poses.rotation[i] * chain.bodies[i].axis;
    k.column[i] = revolute(chain, i) ? Vector3d(k.axis[i].cross(poses.tip - poses.origin[i])) : k.axis[i];
  }
  if (!qdot) return;
  k.tip_velocity.setZero();
  for (int i = 0; i < n; ++i) k.tip_velocity += k.column[i] * (*qdot)[i];
  // omega and the origin's velocity of the body before joint i, accumulated from the base.
  Vector3d omega = Vector3d::Zero(), origin_velocity = Vector3d::Zero(), previous_origin = Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    origin_velocity += omega.cross(poses.origin[i] - previous_origin);  // o_i rides on body i - 1 ...
    if (!revolute(chain, i)) origin_velocity += k.axis[i] * (*qdot)[i];  // ... and slides along z_i
    previous_origin = poses.origin[i];
    k.axis_rate[i] = omega.cross(k.axis[i]);
    k.column_rate[i] = revolute(chain, i) ? Vector3d(k.axis_rate[i].cross(poses.tip - poses.origin[i]) +
                                                      k.axis[i].cross(k.tip_velocity - origin_velocity))
                                          : k.axis_rate[i];
    if (revolute(chain, i)) omega += k.axis[i] * (*qdot)[i];
  }
}

/// The task's rows of the tip Jacobian and of its rate, m x n each.
void task_jacobians(const AxisKinematics& k, int n, int m, MatXQ& j, MatXQ& j_dot) {
  j.resize(m, n);
  j_dot.resize(m, n);
  for (int i = 0; i < n; ++i) {
    j.col(i) = k.column[i].head(m);
    j_dot.col(i) = k.column_rate[i].head(m);
  }
}

}  // namespace

UrdfArmModel::UrdfArmModel(UrdfChain chain, UrdfTask task) : chain_(std::move(chain)), task_(task) {
  if (chain_.chain.dof() < 1 || chain_.chain.dof() > kMaxDof) {
    throw std::invalid_argument("urdf arm: expected 1 to " + std::to_string(kMaxDof) + " joints");
  }
  const Vector3d& g = chain_.chain.gravity;
  kdl_ = std::make_unique<KdlReference>(chain_.kdl, KDL::Vector(g.x(), g.y(), g.z()));
}

UrdfArmModel::~UrdfArmModel() = default;

JointLimits UrdfArmModel::joint_limits() const {
  JointLimits limits{VecQ(dof()), VecQ(dof())};
  for (int i = 0; i < dof(); ++i) {
    limits.lower[i] = chain().bodies[i].lower;
    limits.upper[i] = chain().bodies[i].upper;
  }
  return limits;
}

VecX UrdfArmModel::forward_kinematics(const VecQ& q) const {
  assert(q.size() == dof());
  ChainPoses poses;
  chain_poses(chain(), q, poses);
  return poses.tip.head(task_dim());
}

MatXQ UrdfArmModel::jacobian(const VecQ& q) const {
  assert(q.size() == dof());
  AxisKinematics k;
  axis_kinematics(chain(), q, nullptr, k);
  MatXQ j(task_dim(), dof());
  for (int i = 0; i < dof(); ++i) j.col(i) = k.column[i].head(task_dim());
  return j;
}

MatXQ UrdfArmModel::jacobian_derivative(const VecQ& q, const VecQ& qdot) const {
  assert(q.size() == dof() && qdot.size() == dof());
  AxisKinematics k;
  axis_kinematics(chain(), q, &qdot, k);
  MatXQ j_dot(task_dim(), dof());
  for (int i = 0; i < dof(); ++i) j_dot.col(i) = k.column_rate[i].head(task_dim());
  return j_dot;
}

void UrdfArmModel::task_kinematics(const VecQ& q, const VecQ& qdot, VecX& x, MatXQ& j, MatXQ& j_dot) const {
  assert(q.size() == dof() && qdot.size() == dof());
  AxisKinematics k;
  axis_kinematics(chain(), q, &qdot, k);
  x = k.tip.head(task_dim());
  task_jacobians(k, dof(), task_dim(), j, j_dot);
}

void UrdfArmModel::chain_points(const VecQ& q, const VecQ& qdot, std::vector<ChainPoint>& points) const {
  assert(q.size() == dof() && qdot.size() == dof());
  const int n = dof(), m = task_dim();
  AxisKinematics k;
  axis_kinematics(chain(), q, &qdot, k);
  // Points base to tip: o_0 .. o_{n-1}, then the tip; point k moves with joints c <= k (c < n).
  std::array<Vector3d, kMaxDof + 1> x, v;
  std::array<Vec3Array, kMaxDof + 1> column;
  for (int p = 0; p <= n; ++p) {
    x[p] = p < n ? k.origin[p] : k.tip;
    v[p].setZero();
    for (int c = 0; c <= std::min(p, n - 1); ++c) {
      column[p][c] = revolute(chain(), c) ? Vector3d(k.axis[c].cross(x[p] - k.origin[c])) : k.axis[c];
      v[p] += column[p][c] * qdot[c];
    }
  }
  points.assign(n + 1, ChainPoint{VecX::Zero(m), MatXQ::Zero(m, n), MatXQ::Zero(m, n)});
  for (int p = 0; p <= n; ++p) {
    points[p].x = x[p].head(m);
    for (int c = 0; c <= std::min(p, n - 1); ++c) {
      const Vector3d rate = revolute(chain(), c)
                                ? Vector3d(k.axis_rate[c].cross(x[p] - k.origin[c]) + k.axis[c].cross(v[p] - v[c]))
                                : k.axis_rate[c];
      points[p].j.col(c) = column[p][c].head(m);
      points[p].j_dot.col(c) = rate.head(m);
    }
  }
}

double UrdfArmModel::manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                                    VecQ& gradient_rate) const {
  assert(q.size() == dof() && qdot.size() == dof());
  const int n = dof(), m = task_dim();
  AxisKinematics k;
  axis_kinematics(chain(), q, &qdot, k);
  MatXQ j, j_dot;
  task_jacobians(k, n, m, j, j_dot);
  const MatXX a = j * j.transpose();
  MatXX a_inv;
  const double w = invert_task_matrix(a, a_inv);
  const MatXQ b = a_inv * j;  // dw/dq_c = 2 w <B, dJ/dq_c>
  const MatXX a_dot = j_dot * j.transpose() + j * j_dot.transpose();
  const MatXQ b_dot = a_inv * (j_dot - a_dot * b);
  // B's columns b_i and their rates in 3-D, zero below the task's m coordinates.
  Vec3Array b3, b3_rate;
  for (int i = 0; i < n; ++i) {
    b3[i].setZero();
    b3_rate[i].setZero();
    b3[i].head(m) = b.col(i);
    b3_rate[i].head(m) = b_dot.col(i);
  }
  // <B, dJ/dq_c> = sum_i b_i . (dJ/dq_c)_i, where column i of dJ/dq_c is z_c x J_i for a
  // revolute c before i, z_i x J_c for a revolute i at or before c, zero otherwise. As
  // b . (z_c x J_i) = z_c . (J_i x b) and b . (z_i x J_c) = J_c . (b x z_i), the two parts are a
  // suffix sum over i > c and a prefix sum over revolute i <= c: O(n), not O(n^2). Their rates
  // follow from d/dt (z x J) = z' x J + z x J'.
  VecQ inner = VecQ::Zero(n), inner_rate = VecQ::Zero(n);
  Vector3d j_b = Vector3d::Zero(), j_b_rate = Vector3d::Zero(), j_rate_b = Vector3d::Zero();
  for (int c = n - 1; c >= 0; --c) {  // j_b = sum over i > c of J_i x b_i, and its two rates
    if (revolute(chain(), c)) {
      inner[c] += k.axis[c].dot(j_b);
      inner_rate[c] += k.axis_rate[c].dot(j_b) + k.axis[c].dot(j_b_rate + j_rate_b);
    }
    j_b += k.column[c].cross(b3[c]);
    j_b_rate += k.column[c].cross(b3_rate[c]);
    j_rate_b += k.column_rate[c].cross(b3[c]);
  }
  Vector3d b_z = Vector3d::Zero(), b_rate_z = Vector3d::Zero(), b_z_rate = Vector3d::Zero();
  for (int c = 0; c < n; ++c) {  // b_z = sum over revolute i <= c of b_i x z_i, and its two rates
    if (revolute(chain(), c)) {
      b_z += b3[c].cross(k.axis[c]);
      b_rate_z += b3_rate[c].cross(k.axis[c]);
      b_z_rate += b3[c].cross(k.axis_rate[c]);
    }
    inner[c] += k.column[c].dot(b_z);
    inner_rate[c] += k.column_rate[c].dot(b_z) + k.column[c].dot(b_rate_z + b_z_rate);
  }
  gradient = 2.0 * w * inner;
  const double w_dot = gradient.dot(qdot);
  gradient_rate = 2.0 * w_dot * inner + 2.0 * w * inner_rate;
  return w;
}

MatQQ UrdfArmModel::mass_matrix(const VecQ& q) const {
  assert(q.size() == dof());
  return kdl_->mass_matrix(q);
}

VecQ UrdfArmModel::bias_torque(const VecQ& q, const VecQ& qdot) const {
  assert(q.size() == dof() && qdot.size() == dof());
  return kdl_->inverse_dynamics(q, qdot, VecQ::Zero(dof()));
}

VecQ UrdfArmModel::forward_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& u) const {
  assert(q.size() == dof() && qdot.size() == dof() && u.size() == dof());
  using spatial::Vec6, spatial::Mat6;
  const int n = dof();
  std::array<spatial::Transform, kMaxDof> x;
  std::array<Vec6, kMaxDof> s, bias_acceleration, bias_force, ia_s;
  std::array<Mat6, kMaxDof> articulated;
  std::array<double, kMaxDof> d, u_joint;
  // Outward: velocities, velocity-product accelerations c_i and the bodies' own bias forces.
  Vec6 velocity = Vec6::Zero();
  for (int i = 0; i < n; ++i) {
    const ChainBody& body = chain().bodies[i];
    x[i] = spatial::joint_transform(body, q[i]);
    s[i] = spatial::joint_subspace(body);
    velocity = x[i].motion(velocity) + s[i] * qdot[i];
    bias_acceleration[i] = spatial::cross_motion(velocity, s[i] * qdot[i]);
    articulated[i] = spatial::inertia_matrix(body.inertia);
    bias_force[i] = spatial::cross_force(velocity, articulated[i] * velocity);
  }
  // Inward: articulated inertias and bias forces, each passed to the parent.
  for (int i = n - 1; i >= 0; --i) {
    ia_s[i] = articulated[i] * s[i];
    d[i] = s[i].dot(ia_s[i]);
    u_joint[i] = u[i] - s[i].dot(bias_force[i]);
    if (i == 0) break;
    const Mat6 ia = articulated[i] - ia_s[i] * (ia_s[i] / d[i]).transpose();
    const Vec6 pa = bias_force[i] + ia * bias_acceleration[i] + ia_s[i] * (u_joint[i] / d[i]);
    articulated[i - 1] += x[i].inertia_to_parent(ia);
    bias_force[i - 1] += x[i].force_to_parent(pa);
  }
  // Outward: accelerations, the base accelerating by -g to carry gravity.
  Vec6 acceleration = Vec6::Zero();
  acceleration.tail<3>() = -chain().gravity;
  VecQ qddot(n);
  for (int i = 0; i < n; ++i) {
    acceleration = x[i].motion(acceleration) + bias_acceleration[i];
    qddot[i] = (u_joint[i] - ia_s[i].dot(acceleration)) / d[i];
    acceleration += s[i] * qddot[i];
  }
  return qddot;
}

std::optional<VecQ> UrdfArmModel::inverse_kinematics(const VecX& x) const {
  assert(x.size() == task_dim());
  const JointLimits limits = joint_limits();
  const int n = dof();
  // Starting points: mid-range, then uniform in the ranges (unbounded joints within +-pi).
  std::mt19937 engine(7);
  const auto start = [&](int attempt) {
    VecQ q(n);
    for (int i = 0; i < n; ++i) {
      const double lo = std::max(limits.lower[i], -M_PI), hi = std::min(limits.upper[i], M_PI);
      q[i] = attempt == 0 ? 0.5 * (lo + hi) : std::uniform_real_distribution<double>(lo, hi)(engine);
    }
    return q;
  };
  constexpr double kTolerance = 1e-6, kDamping = 1e-4;
  for (int attempt = 0; attempt < 16; ++attempt) {
    VecQ q = start(attempt);
    for (int iteration = 0; iteration < 200; ++iteration) {
      const VecX error = x - forward_kinematics(q);
      if (error.norm() < kTolerance) return q;
      const MatXQ j = jacobian(q);
      const MatXX damped = j * j.transpose() + kDamping * MatXX::Identity(task_dim(), task_dim());
      q = (q + j.transpose() * damped.inverse() * error).cwiseMax(limits.lower).cwiseMin(limits.upper);
    }
  }
  return std::nullopt;
}

}  // namespace tasksync
