#pragma once
// The ArmDevice of every simulated agent: the RK4 plant with the effects that make it behave like
// hardware (docs/omni.md, "Hardware").

#include "tasksync/plant/arm_device.hpp"
#include "tasksync/plant/arm_plant.hpp"

namespace tasksync {

/// What makes a simulated arm behave like hardware. Every effect is off by default (an ideal arm).
struct DeviceEffects {
  VecQ torque_limit;  ///< |u_j| <= torque_limit_j [N m]; empty: unlimited
  JointFriction friction;
  double encoder_resolution = 0.0;  ///< joint angle quantum [rad/count]; 0: exact angles
  /// Rates from backward differences of the sensed angles through a first-order low-pass of this
  /// cut-off [Hz]; 0: the exact rates.
  double velocity_cutoff_hz = 0.0;
};

/// A simulated arm: RK4 ground truth plus the effects of DeviceEffects, and inelastic stops at the
/// model's joint limits.
class SimulatedArm final : public ArmDevice {
 public:
  /// @param model must outlive the device. @throws std::invalid_argument on bad sizes or values.
  SimulatedArm(const ArmModel& model, const ArmState& initial, int substeps, DeviceEffects effects = {});

  const ArmModel& model() const override { return plant_.model(); }
  const ArmState& sensed() const override { return sensed_; }
  void command(const VecQ& u) override;
  void tick(double dt) override;
  void push(const VecQ& tau_ext) override;

  /// The arm's true state (what the sensors approximate).
  const ArmState& true_state() const { return state_; }
  /// The torque the joints received over the last period, after saturation [N m]; push()'s is
  /// not part of it.
  const VecQ& applied_torque() const { return applied_; }

 private:
  void sense(double dt);

  DeviceEffects effects_;
  JointLimits limits_;
  ArmPlant plant_;
  ArmState state_, sensed_;
  VecQ applied_;
  VecQ external_;         ///< push()'s torque [N m]
  VecQ previous_angles_;  ///< sensed angles of the previous tick, for the rate estimate
};

}  // namespace tasksync
