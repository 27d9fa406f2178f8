#pragma once
// What an agent's servo loop talks to: a device that senses joint angles, takes joint torques and
// advances one servo period at a time. A simulated arm and a hardware backend implement the same
// three calls, so neither the controller nor the runtime knows which one it drives
// (docs/omni.md, "Hardware").

#include "tasksync/plant/arm_model.hpp"
#include "tasksync/plant/arm_state.hpp"

namespace tasksync {

class ArmDevice {
 public:
  virtual ~ArmDevice() = default;
  /// The kinematic model the controller uses with this device (X = h(q), J(q)).
  virtual const ArmModel& model() const = 0;
  /// Joint angles [rad] and rates [rad/s] as sensed at the latest servo tick.
  virtual const ArmState& sensed() const = 0;
  /// Joint torques [N m] to hold over the next servo period (the device may saturate them).
  virtual void command(const VecQ& u) = 0;
  /// One servo period of dt [s]: apply the commanded torque, then sense.
  virtual void tick(double dt) = 0;
  /// A joint torque from outside the arm [N m], held over the following periods until replaced:
  /// the operator's force in force mode, tau_ext = J^T F (docs/operator.md). It adds to the
  /// commanded torque in the dynamics, unsaturated (a hardware backend would render it with its
  /// motors).
  virtual void push(const VecQ& tau_ext) = 0;
};

}  // namespace tasksync
