#pragma once
// Null-space sub-tasks psi for redundant arms (paper Section III.C, eq. 20-21): psi is the negative
// gradient of a convex cost, projected by (I - J+ J) so it never disturbs the task-space motion.

#include <vector>

#include "tasksync/plant/arm_model.hpp"

namespace tasksync {

struct Subtask {
  enum class Kind {
    kNone,
    kJointCentering,  ///< psi_j = -gain (q_j - target_j) on the listed joints, 0 elsewhere
    kManipulability,  ///< psi = gain * grad_q det(J J^T)
  };
  Kind kind = Kind::kNone;
  double gain = 0.0;
  std::vector<int> joints;       ///< 0-based joint indices (joint centring)
  std::vector<double> targets;   ///< [rad], one per listed joint
};

/// psi (size n) and its exact time derivative psi_dot along qdot (size n).
void evaluate_subtask(const Subtask& subtask, const ArmModel& model, const VecQ& q,
                      const VecQ& qdot, VecQ& psi, VecQ& psi_dot);

}  // namespace tasksync
