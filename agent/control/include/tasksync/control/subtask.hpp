#pragma once
// Null-space sub-tasks psi for redundant arms (paper Section III.C, eq. 20-21): psi is the negative
// gradient of a cost, projected by (I - J+ J) so it never disturbs the task-space motion. The
// scenario's `subtask` is a list of terms; psi is their sum, each term weighted by its gain.

#include <vector>

#include "tasksync/plant/arm_model.hpp"

namespace tasksync {

/// Most terms in one agent's `subtask` list, and most obstacles in one term (hostile input).
inline constexpr int kMaxSubtasks = 8;
inline constexpr int kMaxObstacles = 64;

/// An obstacle in the task frame (coordinates sized m).
struct Obstacle {
  enum class Shape { kSphere, kPlane };
  Shape shape = Shape::kSphere;
  VecX centre;          ///< sphere centre [m]
  double radius = 0.0;  ///< sphere radius [m]
  VecX point;           ///< a point of the plane [m]
  VecX normal;          ///< the plane's normal, towards the free side (made unit by the scenario)
};

struct Subtask {
  enum class Kind {
    kNone,
    kJointCentering,     ///< psi_j = -gain (q_j - target_j) on the listed joints, 0 elsewhere
    kManipulability,     ///< psi = gain * grad_q det(J J^T)
    kJointLimits,        ///< psi = -gain * grad_q of Liegeois' distance to the joint ranges
    kObstacleAvoidance,  ///< psi = -gain * grad_q of a barrier on points along the arm
  };
  Kind kind = Kind::kNone;
  double gain = 0.0;
  std::vector<int> joints;       ///< 0-based joint indices (joint centring)
  std::vector<double> targets;   ///< [rad], one per listed joint
  std::vector<double> lower, upper;  ///< joint ranges kept away from [rad], size n (joint limits)
  double clearance = 0.0;        ///< [m] the barrier is 1 at this distance (obstacle avoidance)
  double influence = 0.0;        ///< [m] beyond this distance a point feels nothing
  int link_points = 0;           ///< extra points, evenly spaced, between neighbouring chain points
  std::vector<Obstacle> obstacles;
};

template <class Keys>
void describe(Keys& k, Obstacle& o) {
  k.required("shape", o.shape, {{"sphere", Obstacle::Shape::kSphere}, {"plane", Obstacle::Shape::kPlane}});
  const bool sphere = o.shape == Obstacle::Shape::kSphere;
  k.required_if(sphere, "centre", o.centre);
  k.required_if(sphere, "radius", o.radius);
  k.required_if(!sphere, "point", o.point);
  k.required_if(!sphere, "normal", o.normal);
}

/// The keys of one `subtask` entry; the ranges and sizes are checked by the scenario, which knows
/// the arm. `joints` is read 1-based, as written.
template <class Keys>
void describe(Keys& k, Subtask& s) {
  using K = Subtask::Kind;
  k.required("type", s.kind, {{"none", K::kNone}, {"joint_centering", K::kJointCentering},
                              {"manipulability", K::kManipulability}, {"joint_limits", K::kJointLimits},
                              {"obstacle_avoidance", K::kObstacleAvoidance}});
  k.required_if(s.kind != K::kNone, "gain", s.gain);
  k.required_if(s.kind == K::kJointCentering, "joints", s.joints);
  k.required_if(s.kind == K::kJointCentering, "targets", s.targets);
  k.optional("lower", s.lower);
  k.optional("upper", s.upper);
  k.required_if(s.kind == K::kObstacleAvoidance, "clearance", s.clearance);
  k.required_if(s.kind == K::kObstacleAvoidance, "influence", s.influence);
  k.optional("link_points", s.link_points);
  k.required_if(s.kind == K::kObstacleAvoidance, "obstacles", s.obstacles);
}

/// The barrier on one distance d [m] to an obstacle, and its first two derivatives in d.
struct Barrier {
  double value, slope, curvature;
};
/// ((rho - d) / (rho - c))^3 for d < rho, 0 beyond: 1 at the clearance c, C^2 at the influence rho.
Barrier obstacle_barrier(double d, double clearance, double influence);

/// The signed distance [m] from p to the obstacle's surface (negative inside), its gradient in p
/// and its Hessian in p (m x m).
double obstacle_distance(const Obstacle& o, const VecX& p, VecX& gradient, MatXX& hessian);

/// The points obstacle avoidance acts on: the model's chain points (joint origins and tip) and
/// `link_points` evenly spaced between each neighbouring pair, affine in the chain points, so
/// their Jacobians and rates are the same combinations of the chain points'.
std::vector<ChainPoint> subtask_points(const ArmModel& model, const VecQ& q, const VecQ& qdot, int link_points);

/// psi (size n) and its exact time derivative psi_dot along qdot (size n) of one term.
void evaluate_subtask(const Subtask& subtask, const ArmModel& model, const VecQ& q,
                      const VecQ& qdot, VecQ& psi, VecQ& psi_dot);

/// The sum of every term's psi and psi_dot (eq. 20-21); zero for an empty list. One term gives
/// exactly that term's values.
void evaluate_subtasks(const std::vector<Subtask>& subtasks, const ArmModel& model, const VecQ& q,
                       const VecQ& qdot, VecQ& psi, VecQ& psi_dot);

}  // namespace tasksync
