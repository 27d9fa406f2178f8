#include "tasksync/plant/arm_plant.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>

namespace tasksync {

VecQ JointFriction::torque(const VecQ& qdot) const {
  VecQ tau = VecQ::Zero(qdot.size());
  if (viscous.size() != 0) tau += viscous.cwiseProduct(qdot);
  if (coulomb.size() != 0) {
    for (int j = 0; j < qdot.size(); ++j) tau[j] += coulomb[j] * std::tanh(qdot[j] / coulomb_velocity);
  }
  return tau;
}

ArmPlant::ArmPlant(const ArmModel& model, int substeps, JointFriction friction)
    : model_(model), substeps_(substeps), friction_(std::move(friction)), x_(2 * model.dof()) {
  if (substeps_ < 1) throw std::invalid_argument("integrator.substeps: expected >= 1");
  const int n = model.dof();
  for (const VecQ* v : {&friction_.viscous, &friction_.coulomb}) {
    if (v->size() != 0 && v->size() != n) throw std::invalid_argument("friction: expected one entry per joint");
  }
  if (!(friction_.coulomb_velocity > 0.0)) throw std::invalid_argument("friction: coulomb_velocity must be > 0");
}

void ArmPlant::advance(ArmState& state, const VecQ& u, double dt) {
  const int n = model_.dof();
  assert(state.q.size() == n && state.qdot.size() == n && u.size() == n);
  x_ << state.q, state.qdot;
  const bool friction = !friction_.empty();
  const auto rhs = [this, n, friction, &u](const OdeState& x, OdeState& dxdt, double /*t*/) {
    const VecQ q = x.head(n);
    const VecQ qdot = x.tail(n);
    dxdt.resize(2 * n);
    dxdt << qdot, model_.forward_dynamics(q, qdot, friction ? VecQ(u - friction_.torque(qdot)) : u);
  };
  const double h = dt / substeps_;
  for (int k = 0; k < substeps_; ++k) stepper_.do_step(rhs, x_, 0.0, h);
  state.q = x_.head(n);
  state.qdot = x_.tail(n);
}

}  // namespace tasksync
