#include "tasksync/control/subtask.hpp"

namespace tasksync {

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
  }
}

}  // namespace tasksync
