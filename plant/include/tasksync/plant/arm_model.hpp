#pragma once
// The constant description of a manipulator (STYLE 1): kinematics and ground-truth dynamics as
// pure functions of explicit state. Nothing here knows of controllers, clocks or networks.

#include <vector>

#include "tasksync/plant/types.hpp"

namespace tasksync {

/// Joint ranges [rad], size n each; unbounded joints have infinite bounds.
struct JointLimits {
  VecQ lower, upper;
  bool contains(const VecQ& q) const {
    return (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
  }
};

/// A point fixed to the arm, in the task frame: position x [m] (size m), its Jacobian dx/dq and
/// that Jacobian's rate along qdot (m x n each).
struct ChainPoint {
  VecX x;
  MatXQ j, j_dot;
};

/// A rigid serial manipulator with revolute joints, M(q) q'' + C(q, q') q' + g(q) = u (paper eq. 1),
/// with end-effector position X = h(q) in an m-dimensional task space (eq. 4).
///
/// The sizes below are preconditions, asserted only in builds with assertions: the calls run in
/// the control step, and the states they get were sized once, where they were made (the
/// scenario, SimulatedArm, TaskSpaceController::make_state).
class ArmModel {
 public:
  virtual ~ArmModel() = default;

  /// Number of joints n.
  virtual int dof() const = 0;
  /// Task-space dimension m.
  virtual int task_dim() const = 0;

  /// Mechanical joint ranges; the default is unbounded.
  virtual JointLimits joint_limits() const;

  /// X = h(q) [m], size m; @param q joint angles [rad], size n.
  virtual VecX forward_kinematics(const VecQ& q) const = 0;
  /// J(q) = dh/dq, m x n [m/rad].
  virtual MatXQ jacobian(const VecQ& q) const = 0;
  /// dJ/dt along the joint rates qdot [rad/s], m x n.
  virtual MatXQ jacobian_derivative(const VecQ& q, const VecQ& qdot) const = 0;
  /// X, J and dJ/dt at once, as the controller needs them every step. The default calls the
  /// three above; models override it to share one kinematics pass.
  virtual void task_kinematics(const VecQ& q, const VecQ& qdot, VecX& x, MatXQ& j, MatXQ& j_dot) const;

  /// The chain's points base to tip: joint 1's origin to joint n's, then the tip (n + 1), for
  /// the obstacle-avoidance sub-task. Planar arms and URDF chains give them; the default throws
  /// std::logic_error (the Omni, never redundant, runs no sub-task).
  virtual void chain_points(const VecQ& q, const VecQ& qdot, std::vector<ChainPoint>& points) const;

  /// Manipulability w(q) = det(J J^T), its gradient dw/dq (size n) and the gradient's rate of
  /// change d/dt (dw/dq) = (d^2 w / dq^2) qdot (size n), for the manipulability sub-task.
  virtual double manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                                VecQ& gradient_rate) const = 0;

  /// Ground-truth joint-space inertia M(q), n x n [kg m^2].
  virtual MatQQ mass_matrix(const VecQ& q) const = 0;
  /// Ground-truth C(q, qdot) qdot + g(q), size n [N m].
  virtual VecQ bias_torque(const VecQ& q, const VecQ& qdot) const = 0;

  /// Joint accelerations [rad/s^2] under torque u [N m]: M^-1 (u - C q' - g). Models may
  /// override it to share work between M and the bias.
  virtual VecQ forward_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& u) const;
};

/// det(A), and A^-1 into `inverse`, of an m x m task-space matrix such as J J^T (1 <= m <= 3),
/// by Eigen's closed forms for fixed sizes instead of the LU that the dynamic type would take.
double invert_task_matrix(const MatXX& a, MatXX& inverse);

}  // namespace tasksync
