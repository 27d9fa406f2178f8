#include "tasksync/plant/arm_plant.hpp"

#include <stdexcept>

namespace tasksync {

ArmPlant::ArmPlant(const ArmModel& model, int substeps)
    : model_(model), substeps_(substeps), x_(2 * model.dof()) {
  if (substeps_ < 1) throw std::invalid_argument("integrator.substeps: expected >= 1");
}

void ArmPlant::advance(ArmState& state, const VecQ& u, double dt) {
  const int n = model_.dof();
  x_ << state.q, state.qdot;
  const auto rhs = [this, n, &u](const OdeState& x, OdeState& dxdt, double /*t*/) {
    const VecQ q = x.head(n);
    const VecQ qdot = x.tail(n);
    dxdt.resize(2 * n);
    dxdt << qdot, model_.forward_dynamics(q, qdot, u);
  };
  const double h = dt / substeps_;
  for (int k = 0; k < substeps_; ++k) stepper_.do_step(rhs, x_, 0.0, h);
  state.q = x_.head(n);
  state.qdot = x_.tail(n);
}

}  // namespace tasksync
