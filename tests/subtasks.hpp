#pragma once
// Sub-task terms for tests, each set through its own fields (Subtask has many, most of them
// another type's).

#include <utility>
#include <vector>

#include "tasksync/control/subtask.hpp"

namespace tasksync::test {

inline Subtask centring_term(double gain, std::vector<int> joints, std::vector<double> targets) {
  Subtask s;
  s.kind = Subtask::Kind::kJointCentering;
  s.gain = gain;
  s.joints = std::move(joints);
  s.targets = std::move(targets);
  return s;
}

inline Subtask manipulability_term(double gain) {
  Subtask s;
  s.kind = Subtask::Kind::kManipulability;
  s.gain = gain;
  return s;
}

}  // namespace tasksync::test
