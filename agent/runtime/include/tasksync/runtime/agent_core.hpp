#pragma once
// One agent's computation: its plant and its controller, stepped in two phases so that every
// agent's output r_i exists before anyone computes its synchronizing control. Shared by the
// in-process simulator and the agent processes (through AgentNode).

#include <memory>
#include <span>

#include "tasksync/control/sync_law.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

class AgentCore {
 public:
  AgentCore(const AgentSpec& spec, int substeps);
  AgentCore(const AgentCore&) = delete;
  AgentCore& operator=(const AgentCore&) = delete;

  int id() const { return id_; }
  const ArmModel& model() const { return *model_; }
  const Regressor& regressor() const { return *regressor_; }
  const TaskSpaceController& controller() const { return controller_; }
  const ArmDevice& device() const { return *device_; }
  /// The arm's state as its device senses it (what the controller uses).
  const ArmState& arm() const { return device_->sensed(); }
  const ControllerState& state() const { return state_; }

  /// Phase 1 at t_k: the output r_i (state().r) from the arm state and Xd(t_k).
  StepStatus compute_output(const TrajectorySample& desired);
  /// Phase 2 at t_k: tau_i from the neighbours' r_j, then u (eq. 8). The neighbour span is read.
  void compute_torque(SyncLaw law, double ks, std::span<const NeighbourOutput> neighbours);
  /// A task-space force on the end effector from outside [N], size m: tau_ext = J^T F with J at
  /// t_k (compute_output's), held by the device until the next push.
  void push(const VecX& force);
  /// Advances over [t_k, t_k + dt]: Theta_hat by eq. 9 (explicit Euler), the device by one servo
  /// period under u (and the pushed torque).
  void advance(double dt);

 private:
  int id_;
  std::unique_ptr<ArmModel> model_;
  std::unique_ptr<Regressor> regressor_;
  std::unique_ptr<ArmDevice> device_;
  TaskSpaceController controller_;
  ControllerState state_;
};

}  // namespace tasksync
