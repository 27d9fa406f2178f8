#include "tasksync/runtime/agent_core.hpp"

namespace tasksync {

AgentCore::AgentCore(const AgentSpec& spec, int substeps)
    : id_(spec.id),
      model_(std::make_unique<PlanarArmModel>(spec.links, spec.gravity)),
      regressor_(std::make_unique<PlanarArmRegressor>(model_->dof(), model_->gravity())),
      plant_(*model_, substeps),
      controller_(*model_, *regressor_, spec.gains),
      arm_{spec.q0, spec.qdot0},
      state_(controller_.make_state(spec.theta_hat0)) {}

StepStatus AgentCore::compute_output(const TrajectorySample& desired) {
  return controller_.compute_output(arm_, desired, state_);
}

void AgentCore::compute_torque(SyncLaw law, double ks, std::span<const NeighbourOutput> neighbours) {
  controller_.compute_torque(sync_torque(law, ks, state_.r, neighbours), state_);
}

void AgentCore::advance(double dt) {
  controller_.update_parameters(dt, state_);
  plant_.advance(arm_, state_.u, dt);
}

}  // namespace tasksync
