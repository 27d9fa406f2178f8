#include "tasksync/plant/planar_arm.hpp"

#include <Eigen/LU>  // the fixed-size inverses of invert_task_matrix
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace tasksync {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec2Array = std::array<Vec2, kMaxDof>;

/// Rotation by +90 degrees: d/dphi (cos phi, sin phi) = perp(cos phi, sin phi).
Vec2 perp(const Vec2& v) { return {-v.y(), v.x()}; }

double cross(const Vec2& a, const Vec2& b) { return a.x() * b.y() - a.y() * b.x(); }

/// Unit vectors e_a = (cos phi_a, sin phi_a) of every link's absolute angle phi = cumsum(q).
Vec2Array link_directions(const VecQ& q) {
  Vec2Array e;
  double phi = 0.0;
  for (int a = 0; a < q.size(); ++a) {
    phi += q[a];
    e[a] = {std::cos(phi), std::sin(phi)};
  }
  return e;
}

/// Absolute link rates phi'_a = sum_{c <= a} qdot_c.
VecQ link_rates(const VecQ& qdot) {
  VecQ phi_dot(qdot.size());
  double sum = 0.0;
  for (int a = 0; a < qdot.size(); ++a) phi_dot[a] = (sum += qdot[a]);
  return phi_dot;
}

/// K_b = sum_{a >= b} w_a l_a e_a: the vector from joint b to the tip (w = 1), or its weighted
/// counterpart (w = phi'), for every joint b.
Vec2Array tip_vectors(const std::vector<PlanarLink>& links, const Vec2Array& e, const VecQ* weight) {
  const int n = static_cast<int>(links.size());
  Vec2Array k;
  Vec2 sum = Vec2::Zero();
  for (int b = n - 1; b >= 0; --b) {
    sum += (weight ? (*weight)[b] : 1.0) * links[b].length * e[b];
    k[b] = sum;
  }
  return k;
}

/// Solves M x = b in place for symmetric positive definite M by Cholesky, M = L L^T, with L
/// overwriting the lower triangle of `m`. Written out because at n <= kMaxDof Eigen's LLT<MatQQ>
/// spends more on set-up (L1 norm, blocking, out-of-line triangular solves) than on arithmetic.
/// Same operations in the same order as Eigen's unblocked LLT and triangular solves: identical
/// to the bit for n <= 4; above, Eigen pairs SIMD lanes in the back substitution's dot products
/// (a last-bit difference).
void cholesky_solve_in_place(MatQQ& m, VecQ& x) {
  const int n = static_cast<int>(m.rows());
  for (int k = 0; k < n; ++k) {
    double pivot = m(k, k);
    if (k > 0) {
      double row_squared = m(k, 0) * m(k, 0);
      for (int j = 1; j < k; ++j) row_squared += m(k, j) * m(k, j);
      pivot -= row_squared;
    }
    pivot = std::sqrt(pivot);  // NaN if M is not positive definite: a non-finite state
    m(k, k) = pivot;
    for (int i = k + 1; i < n; ++i) {
      if (k > 0) {
        double dot = m(i, 0) * m(k, 0);
        for (int j = 1; j < k; ++j) dot += m(i, j) * m(k, j);
        m(i, k) -= dot;
      }
      m(i, k) /= pivot;
    }
  }
  for (int i = 0; i < n; ++i) {  // L y = b, column by column
    x[i] /= m(i, i);
    for (int s = i + 1; s < n; ++s) x[s] -= x[i] * m(s, i);
  }
  for (int i = n - 1; i >= 0; --i) {  // L^T x = y, row by row
    if (i + 1 < n) {
      double dot = m(i + 1, i) * x[i + 1];
      for (int j = i + 2; j < n; ++j) dot += m(j, i) * x[j];
      x[i] -= dot;
    }
    x[i] /= m(i, i);
  }
}

}  // namespace

VecQ ArmModel::forward_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& u) const {
  MatQQ m = mass_matrix(q);
  VecQ acceleration = u - bias_torque(q, qdot);
  cholesky_solve_in_place(m, acceleration);
  return acceleration;
}

void ArmModel::task_kinematics(const VecQ& q, const VecQ& qdot, VecX& x, MatXQ& j, MatXQ& j_dot) const {
  x = forward_kinematics(q);
  j = jacobian(q);
  j_dot = jacobian_derivative(q, qdot);
}

double invert_task_matrix(const MatXX& a, MatXX& inverse) {
  assert(a.rows() == a.cols() && a.rows() >= 1 && a.rows() <= kMaxTaskDim);
  inverse.resize(a.rows(), a.cols());
  switch (a.rows()) {
    case 1:
      inverse(0, 0) = 1.0 / a(0, 0);
      return a(0, 0);
    case 2: {
      const Eigen::Matrix2d fixed = a;
      inverse = fixed.inverse();
      return fixed.determinant();
    }
    default: {
      const Eigen::Matrix3d fixed = a;
      inverse = fixed.inverse();
      return fixed.determinant();
    }
  }
}

JointLimits ArmModel::joint_limits() const {
  const double inf = std::numeric_limits<double>::infinity();
  return {VecQ::Constant(dof(), -inf), VecQ::Constant(dof(), inf)};
}

void ArmModel::chain_points(const VecQ&, const VecQ&, std::vector<ChainPoint>&) const {
  throw std::logic_error("this arm model gives no chain points (obstacle avoidance needs a planar or URDF arm)");
}

PlanarArmModel::PlanarArmModel(std::vector<PlanarLink> links, double gravity)
    : links_(std::move(links)), gravity_(gravity) {
  if (links_.empty() || links_.size() > static_cast<size_t>(kMaxDof)) {
    throw std::invalid_argument("planar arm: expected 1 to " + std::to_string(kMaxDof) +
                                " links, got " + std::to_string(links_.size()));
  }
  for (size_t j = 0; j < links_.size(); ++j) {
    const PlanarLink& l = links_[j];
    for (double value : {l.length, l.mass, l.inertia}) {
      if (!(value > 0.0) || !std::isfinite(value)) {
        throw std::invalid_argument("planar arm: link " + std::to_string(j + 1) +
                                    ": length, mass and inertia must be positive and finite");
      }
    }
  }
  if (!std::isfinite(gravity_)) throw std::invalid_argument("planar arm: gravity must be finite");
}

VecX PlanarArmModel::forward_kinematics(const VecQ& q) const {
  assert(q.size() == dof());
  return tip_vectors(links_, link_directions(q), nullptr)[0];
}

MatXQ PlanarArmModel::jacobian(const VecQ& q) const {
  assert(q.size() == dof());
  const Vec2Array k = tip_vectors(links_, link_directions(q), nullptr);
  MatXQ j(2, dof());
  for (int c = 0; c < dof(); ++c) j.col(c) = perp(k[c]);  // column c: perp(tip - joint_c)
  return j;
}

MatXQ PlanarArmModel::jacobian_derivative(const VecQ& q, const VecQ& qdot) const {
  assert(q.size() == dof() && qdot.size() == dof());
  const VecQ phi_dot = link_rates(qdot);
  const Vec2Array kd = tip_vectors(links_, link_directions(q), &phi_dot);
  MatXQ jd(2, dof());
  for (int c = 0; c < dof(); ++c) jd.col(c) = -kd[c];  // d/dt perp(K_c) = perp(perp(Kd_c))
  return jd;
}

// Joint k's origin o_k = sum_{a<k} l_a e_a (o_n the tip); column c < k of its Jacobian is
// perp(o_k - o_c), and that column's rate -sum_{c<=a<k} l_a phi'_a e_a; columns c >= k are 0.
void PlanarArmModel::chain_points(const VecQ& q, const VecQ& qdot, std::vector<ChainPoint>& points) const {
  assert(q.size() == dof() && qdot.size() == dof());
  const int n = dof();
  const Vec2Array e = link_directions(q);
  const VecQ phi_dot = link_rates(qdot);
  points.assign(n + 1, ChainPoint{VecX::Zero(2), MatXQ::Zero(2, n), MatXQ::Zero(2, n)});
  for (int k = 1; k <= n; ++k) {
    Vec2 to_point = Vec2::Zero(), rate = Vec2::Zero();  // o_k - o_c and its column's rate, c = k-1 down to 0
    for (int c = k - 1; c >= 0; --c) {
      to_point += links_[c].length * e[c];
      rate -= links_[c].length * phi_dot[c] * e[c];
      points[k].j.col(c) = perp(to_point);
      points[k].j_dot.col(c) = rate;
    }
    points[k].x = to_point;
  }
}

// Cauchy-Binet: det(J J^T) = sum_{i<j} mu_ij^2 with mu_ij = det[J_i J_j] = K_i x K_j, where
// dK_b/dq_c = perp(K_max(b,c)) and dK_b/dt = perp(Kd_b).
double PlanarArmModel::manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                                      VecQ& gradient_rate) const {
  assert(q.size() == dof() && qdot.size() == dof());
  const int n = dof();
  const Vec2Array e = link_directions(q);
  const VecQ phi_dot = link_rates(qdot);
  const Vec2Array k = tip_vectors(links_, e, nullptr);
  const Vec2Array kd = tip_vectors(links_, e, &phi_dot);
  gradient.setZero(n);
  gradient_rate.setZero(n);
  double w = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      const double mu = cross(k[i], k[j]);
      const double mu_dot = -kd[i].dot(k[j]) + k[i].dot(kd[j]);
      w += mu * mu;
      for (int c = 0; c < n; ++c) {
        const int ic = std::max(i, c);
        const int jc = std::max(j, c);
        const double dmu = -k[ic].dot(k[j]) + k[i].dot(k[jc]);
        const double dmu_dot = -(perp(kd[ic]).dot(k[j]) + k[ic].dot(perp(kd[j]))) +
                               (perp(kd[i]).dot(k[jc]) + k[i].dot(perp(kd[jc])));
        gradient[c] += 2.0 * mu * dmu;
        gradient_rate[c] += 2.0 * (mu_dot * dmu + mu * dmu_dot);
      }
    }
  }
  return w;
}

namespace {
/// P_{k,c} = sum_{c <= a < k} l_a e_a + lc_k e_k: centre of mass of link k seen from joint c
/// (c <= k), so that the centre-of-mass Jacobian column is perp(P_{k,c}).
Vec2 com_from_joint(const std::vector<PlanarLink>& links, const Vec2Array& e, int k, int c) {
  Vec2 p = 0.5 * links[k].length * e[k];
  for (int a = c; a < k; ++a) p += links[a].length * e[a];
  return p;
}
}  // namespace

// One pass over the links fills M (if asked) and C qdot + g (if asked) from the same
// centre-of-mass vectors P_{k,c}, computed once per (k, c).
void PlanarArmModel::dynamics(const VecQ& q, const VecQ* qdot, MatQQ* mass, VecQ* bias) const {
  const int n = dof();
  const Vec2Array e = link_directions(q);
  VecQ phi_dot;
  if (bias) phi_dot = link_rates(*qdot);
  if (mass) mass->setZero(n, n);
  if (bias) bias->setZero(n);
  Vec2Array p;
  for (int k = 0; k < n; ++k) {
    for (int c = 0; c <= k; ++c) p[c] = com_from_joint(links_, e, k, c);
    if (mass) {
      // Link k moves with joints 0..k; its angular-velocity Jacobian is ones on those joints.
      for (int c = 0; c <= k; ++c) {
        for (int d = 0; d <= c; ++d) {
          const double value = links_[k].mass * p[c].dot(p[d]) + links_[k].inertia;
          (*mass)(c, d) += value;
          if (d != c) (*mass)(d, c) += value;
        }
      }
    }
    if (bias) {
      // Acceleration of link k's centre of mass at q'' = 0 (centripetal terms only).
      Vec2 bias_acc = -0.5 * links_[k].length * phi_dot[k] * phi_dot[k] * e[k];
      for (int a = 0; a < k; ++a) bias_acc -= links_[a].length * phi_dot[a] * phi_dot[a] * e[a];
      const Vec2 weight_and_inertial = links_[k].mass * (bias_acc + Vec2(0.0, gravity_));
      for (int c = 0; c <= k; ++c) (*bias)[c] += perp(p[c]).dot(weight_and_inertial);
    }
  }
}

MatQQ PlanarArmModel::mass_matrix(const VecQ& q) const {
  assert(q.size() == dof());
  MatQQ m;
  dynamics(q, nullptr, &m, nullptr);
  return m;
}

VecQ PlanarArmModel::bias_torque(const VecQ& q, const VecQ& qdot) const {
  assert(q.size() == dof() && qdot.size() == dof());
  VecQ tau;
  dynamics(q, &qdot, nullptr, &tau);
  return tau;
}

VecQ PlanarArmModel::forward_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& u) const {
  assert(q.size() == dof() && qdot.size() == dof() && u.size() == dof());
  MatQQ m;
  VecQ bias;
  dynamics(q, &qdot, &m, &bias);
  VecQ acceleration = u - bias;
  cholesky_solve_in_place(m, acceleration);
  return acceleration;
}

}  // namespace tasksync
