#include "tasksync/runtime/agent_core.hpp"

namespace tasksync {

AgentCore::AgentCore(const AgentSpec& spec, int substeps)
    : id_(spec.id),
      model_(make_model(spec.plant)),
      regressor_(make_regressor(spec.plant)),
      device_(make_device(spec.plant, *model_, ArmState{spec.q0, spec.qdot0}, substeps)),
      controller_(*model_, *regressor_, spec.gains),
      state_(controller_.make_state(spec.theta_hat0)) {}

StepStatus AgentCore::compute_output(const TrajectorySample& desired) {
  return controller_.compute_output(device_->sensed(), desired, state_);
}

void AgentCore::compute_torque(SyncLaw law, double ks, std::span<const NeighbourOutput> neighbours) {
  controller_.compute_torque(sync_torque(law, ks, state_.r, neighbours), state_);
}

void AgentCore::push(const VecX& force) { device_->push(state_.j.transpose() * force); }

void AgentCore::advance(double dt) {
  controller_.update_parameters(dt, state_);
  device_->command(state_.u);
  device_->tick(dt);
}

}  // namespace tasksync
