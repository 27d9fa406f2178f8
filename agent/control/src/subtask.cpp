#include "tasksync/control/subtask.hpp"

#include <cmath>

namespace tasksync {

Barrier obstacle_barrier(double d, double clearance, double influence) {
  if (d >= influence) return {0.0, 0.0, 0.0};
  const double width = influence - clearance, u = (influence - d) / width;
  return {u * u * u, -3.0 * u * u / width, 6.0 * u / (width * width)};
}

double obstacle_distance(const Obstacle& o, const VecX& p, VecX& gradient, MatXX& hessian) {
  const int m = static_cast<int>(p.size());
  if (o.shape == Obstacle::Shape::kPlane) {
    gradient = o.normal;
    hessian.setZero(m, m);
    return o.normal.dot(p - o.point);
  }
  // d = |p - c| - r: grad = u = (p - c)/|p - c|, Hessian (I - u u^T)/|p - c|. At the centre the
  // direction is undefined; there the point feels no push (a point deep inside: bad input anyway).
  const VecX offset = p - o.centre;
  const double norm = offset.norm();
  if (!(norm > 0.0)) {
    gradient.setZero(m);
    hessian.setZero(m, m);
    return -o.radius;
  }
  gradient = offset / norm;
  hessian = (MatXX::Identity(m, m) - gradient * gradient.transpose()) / norm;
  return norm - o.radius;
}

std::vector<ChainPoint> subtask_points(const ArmModel& model, const VecQ& q, const VecQ& qdot, int link_points) {
  std::vector<ChainPoint> chain;
  model.chain_points(q, qdot, chain);
  std::vector<ChainPoint> points;
  for (size_t k = 0; k < chain.size(); ++k) {
    points.push_back(chain[k]);
    if (k + 1 == chain.size()) break;
    for (int i = 1; i <= link_points; ++i) {
      const double s = static_cast<double>(i) / (link_points + 1);
      const ChainPoint& a = chain[k];
      const ChainPoint& b = chain[k + 1];
      points.push_back({(1.0 - s) * a.x + s * b.x, (1.0 - s) * a.j + s * b.j, (1.0 - s) * a.j_dot + s * b.j_dot});
    }
  }
  return points;
}

namespace {

/// Liegeois (1977), "Automatic supervisory control of the configuration and behavior of multibody
/// mechanisms", eq. for z(q): z = (1/n) sum_i ((q_i - a_i) / (a_i - q_i,max))^2 with a_i the middle
/// of joint i's range; psi = -gain dz/dq. Unbounded joints add nothing.
void joint_limits(const Subtask& s, const VecQ& q, const VecQ& qdot, VecQ& psi, VecQ& psi_dot) {
  const int n = static_cast<int>(q.size());
  for (int i = 0; i < n; ++i) {
    const double half = 0.5 * (s.upper[i] - s.lower[i]);
    if (!std::isfinite(half)) continue;
    const double middle = 0.5 * (s.upper[i] + s.lower[i]), weight = -s.gain * 2.0 / (n * half * half);
    psi[i] = weight * (q[i] - middle);
    psi_dot[i] = weight * qdot[i];
  }
}

/// U = sum over points p and obstacles of obstacle_barrier(d(p)); psi = -gain dU/dq
/// = -gain sum J_p^T phi' grad d, and its rate -gain sum (J_p'^T grad U + J_p^T H_U J_p qdot) with
/// H_U = phi'' grad d grad d^T + phi' H_d.
void obstacle_avoidance(const Subtask& s, const ArmModel& model, const VecQ& q, const VecQ& qdot, VecQ& psi,
                        VecQ& psi_dot) {
  VecX grad_d;
  MatXX hess_d;
  for (const ChainPoint& p : subtask_points(model, q, qdot, s.link_points)) {
    const VecX p_dot = p.j * qdot;
    for (const Obstacle& o : s.obstacles) {
      const Barrier b = obstacle_barrier(obstacle_distance(o, p.x, grad_d, hess_d), s.clearance, s.influence);
      if (b.slope == 0.0) continue;
      const VecX grad_u = b.slope * grad_d;
      const VecX hess_u_pdot = b.curvature * grad_d * grad_d.dot(p_dot) + b.slope * (hess_d * p_dot);
      psi -= s.gain * (p.j.transpose() * grad_u);
      psi_dot -= s.gain * (p.j_dot.transpose() * grad_u + p.j.transpose() * hess_u_pdot);
    }
  }
}

}  // namespace

void evaluate_subtask(const Subtask& subtask, const ArmModel& model, const VecQ& q,
                      const VecQ& qdot, VecQ& psi, VecQ& psi_dot) {
  const int n = model.dof();
  psi.setZero(n);
  psi_dot.setZero(n);
  switch (subtask.kind) {
    case Subtask::Kind::kNone:
      break;
    case Subtask::Kind::kJointCentering:
      for (size_t k = 0; k < subtask.joints.size(); ++k) {
        const int j = subtask.joints[k];
        psi[j] = -subtask.gain * (q[j] - subtask.targets[k]);
        psi_dot[j] = -subtask.gain * qdot[j];
      }
      break;
    case Subtask::Kind::kManipulability: {
      model.manipulability(q, qdot, psi, psi_dot);
      psi *= subtask.gain;
      psi_dot *= subtask.gain;
      break;
    }
    case Subtask::Kind::kJointLimits:
      joint_limits(subtask, q, qdot, psi, psi_dot);
      break;
    case Subtask::Kind::kObstacleAvoidance:
      obstacle_avoidance(subtask, model, q, qdot, psi, psi_dot);
      break;
  }
}

void evaluate_subtasks(const std::vector<Subtask>& subtasks, const ArmModel& model, const VecQ& q,
                       const VecQ& qdot, VecQ& psi, VecQ& psi_dot) {
  if (subtasks.empty()) {
    psi.setZero(model.dof());
    psi_dot.setZero(model.dof());
    return;
  }
  // The first term is written, not added to zero, so one term is that term to the bit.
  evaluate_subtask(subtasks.front(), model, q, qdot, psi, psi_dot);
  VecQ term(model.dof()), term_dot(model.dof());
  for (size_t k = 1; k < subtasks.size(); ++k) {
    evaluate_subtask(subtasks[k], model, q, qdot, term, term_dot);
    psi += term;
    psi_dot += term_dot;
  }
}

}  // namespace tasksync
