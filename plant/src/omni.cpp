#include "tasksync/plant/omni.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>
#include <string>

#include "tasksync/plant/kdl_reference.hpp"

namespace tasksync {
namespace {

void require_positive(double value, const char* name) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    throw std::invalid_argument(std::string("omni: ") + name + " must be positive and finite");
  }
}

void require_range(double lower, double upper, const char* name) {
  if (!(lower < upper)) throw std::invalid_argument(std::string("omni: empty joint range for ") + name);
}

/// The trigonometry every kinematic quantity shares: rho (horizontal reach) and h (height) and
/// their partial derivatives along q2 and q3 (neither depends on q1).
struct Geometry {
  double s1, c1, s3, c3;
  double rho, rho2, rho3;  ///< rho and d rho / dq2, d rho / dq3
  double h2, h3;           ///< d h / dq2, d h / dq3
  double ssig, csig;       ///< sin, cos of sigma = q2 + q3
  double s2, c2;

  Geometry(const OmniParameters& p, const VecQ& q)
      : s1(std::sin(q[0])), c1(std::cos(q[0])), s3(std::sin(q[2])), c3(std::cos(q[2])),
        ssig(std::sin(q[1] + q[2])), csig(std::cos(q[1] + q[2])), s2(std::sin(q[1])), c2(std::cos(q[1])) {
    rho = p.l1 * c2 + p.l2 * ssig;
    rho2 = -p.l1 * s2 + p.l2 * csig;
    rho3 = p.l2 * csig;
    h2 = p.l1 * c2 + p.l2 * ssig;
    h3 = p.l2 * ssig;
  }
};

}  // namespace

OmniModel::OmniModel(OmniParameters parameters) : parameters_(parameters) {
  const OmniParameters& p = parameters_;
  for (auto [value, name] : {std::pair{p.l1, "l1"}, {p.l2, "l2"}, {p.m2, "m2"}, {p.m3, "m3"},
                             {p.turret_inertia, "turret_inertia"}, {p.upper_axial, "upper_axial"},
                             {p.upper_transverse, "upper_transverse"}, {p.upper_pitch, "upper_pitch"},
                             {p.lower_axial, "lower_axial"}, {p.lower_transverse, "lower_transverse"},
                             {p.lower_pitch, "lower_pitch"}}) {
    require_positive(value, name);
  }
  if (!std::isfinite(p.gravity)) throw std::invalid_argument("omni: gravity must be finite");
  require_range(p.q1_min, p.q1_max, "q1");
  require_range(p.q2_min, p.q2_max, "q2");
  require_range(p.q3_min, p.q3_max, "q3");
  kdl_ = std::make_unique<KdlReference>(p);
}

OmniModel::~OmniModel() = default;

JointLimits OmniModel::joint_limits() const {
  const OmniParameters& p = parameters_;
  JointLimits limits{VecQ(3), VecQ(3)};
  limits.lower << p.q1_min, p.q2_min, p.q3_min;
  limits.upper << p.q1_max, p.q2_max, p.q3_max;
  return limits;
}

VecX OmniModel::forward_kinematics(const VecQ& q) const {
  assert(q.size() == 3);
  const Geometry g(parameters_, q);
  VecX x(3);
  x << g.rho * g.s1, parameters_.l1 * g.s2 - parameters_.l2 * g.csig, g.rho * g.c1;
  return x;
}

MatXQ OmniModel::jacobian(const VecQ& q) const {
  assert(q.size() == 3);
  const Geometry g(parameters_, q);
  MatXQ j(3, 3);
  j << g.rho * g.c1, g.rho2 * g.s1, g.rho3 * g.s1,  //
      0.0, g.h2, g.h3,                              //
      -g.rho * g.s1, g.rho2 * g.c1, g.rho3 * g.c1;
  return j;
}

MatXQ OmniModel::jacobian_derivative(const VecQ& q, const VecQ& qdot) const {
  assert(q.size() == 3 && qdot.size() == 3);
  const OmniParameters& p = parameters_;
  const Geometry g(p, q);
  const double sigma_dot = qdot[1] + qdot[2];
  const double rho_dot = g.rho2 * qdot[1] + g.rho3 * qdot[2];
  const double rho2_dot = -p.l1 * g.c2 * qdot[1] - p.l2 * g.ssig * sigma_dot;
  const double rho3_dot = -p.l2 * g.ssig * sigma_dot;
  const double h2_dot = -p.l1 * g.s2 * qdot[1] + p.l2 * g.csig * sigma_dot;
  const double h3_dot = p.l2 * g.csig * sigma_dot;
  const double w1 = qdot[0];
  MatXQ jdot(3, 3);
  jdot << rho_dot * g.c1 - g.rho * g.s1 * w1, rho2_dot * g.s1 + g.rho2 * g.c1 * w1,
      rho3_dot * g.s1 + g.rho3 * g.c1 * w1,  //
      0.0, h2_dot, h3_dot,                   //
      -rho_dot * g.s1 - g.rho * g.c1 * w1, rho2_dot * g.c1 - g.rho2 * g.s1 * w1,
      rho3_dot * g.c1 - g.rho3 * g.s1 * w1;
  return jdot;
}

double OmniModel::manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                                 VecQ& gradient_rate) const {
  assert(q.size() == 3 && qdot.size() == 3);
  const OmniParameters& p = parameters_;
  const Geometry g(p, q);
  // det J = -l1 l2 rho cos q3: the yaw column (length rho) is orthogonal to the arm's plane, where
  // the planar 2-link determinant is -l1 l2 cos q3.
  const double k = p.l1 * p.l1 * p.l2 * p.l2;
  const double c3sq = g.c3 * g.c3, cs = g.c3 * g.s3;
  const double sigma_dot = qdot[1] + qdot[2];
  const double rho_dot = g.rho2 * qdot[1] + g.rho3 * qdot[2];
  const double rho2_dot = -p.l1 * g.c2 * qdot[1] - p.l2 * g.ssig * sigma_dot;
  const double rho3_dot = -p.l2 * g.ssig * sigma_dot;
  const double c3sq_dot = -2.0 * cs * qdot[2];
  const double cs_dot = (c3sq - g.s3 * g.s3) * qdot[2];
  gradient.resize(3);
  gradient_rate.resize(3);
  gradient << 0.0, 2.0 * k * g.rho * g.rho2 * c3sq, 2.0 * k * (g.rho * g.rho3 * c3sq - g.rho * g.rho * cs);
  gradient_rate << 0.0,
      2.0 * k * ((rho_dot * g.rho2 + g.rho * rho2_dot) * c3sq + g.rho * g.rho2 * c3sq_dot),
      2.0 * k * ((rho_dot * g.rho3 + g.rho * rho3_dot) * c3sq + g.rho * g.rho3 * c3sq_dot -
                 2.0 * g.rho * rho_dot * cs - g.rho * g.rho * cs_dot);
  return k * g.rho * g.rho * c3sq;
}

MatQQ OmniModel::mass_matrix(const VecQ& q) const {
  assert(q.size() == 3);
  return kdl_->mass_matrix(q);
}

VecQ OmniModel::bias_torque(const VecQ& q, const VecQ& qdot) const {
  assert(q.size() == 3 && qdot.size() == 3);
  return kdl_->inverse_dynamics(q, qdot, VecQ::Zero(3));
}

std::optional<VecQ> OmniModel::inverse_kinematics(const VecX& x) const {
  if (x.size() != 3) throw std::invalid_argument("omni: inverse_kinematics expects a 3-D point");
  const OmniParameters& p = parameters_;
  const double rho = std::hypot(x[0], x[2]), h = x[1];
  // |X|^2 = l1^2 + l2^2 + 2 l1 l2 sin q3 (law of cosines, the arms perpendicular at q3 = 0).
  const double sin_q3 = (rho * rho + h * h - p.l1 * p.l1 - p.l2 * p.l2) / (2.0 * p.l1 * p.l2);
  if (!(std::abs(sin_q3) <= 1.0)) return std::nullopt;
  VecQ q(3);
  q[2] = std::asin(sin_q3);
  // In the arm's plane the tip is the vector (l1 + l2 sin q3, -l2 cos q3) turned by q2.
  q[1] = std::atan2(h, rho) - std::atan2(-p.l2 * std::cos(q[2]), p.l1 + p.l2 * sin_q3);
  q[0] = std::atan2(x[0], x[2]);
  if (!joint_limits().contains(q)) return std::nullopt;
  return q;
}

}  // namespace tasksync
