#include "tasksync/runtime/plant_spec.hpp"

#include <algorithm>

namespace tasksync {

std::string PlantSpec::type_name() const {
  return type == Type::kPhantomOmni ? "phantom_omni" : "planar_arm";
}

int PlantSpec::dof() const { return type == Type::kPhantomOmni ? 3 : static_cast<int>(links.size()); }

std::unique_ptr<ArmModel> make_model(const PlantSpec& spec) {
  if (spec.type == PlantSpec::Type::kPhantomOmni) return std::make_unique<OmniModel>(spec.omni);
  return std::make_unique<PlanarArmModel>(spec.links, spec.gravity);
}

std::unique_ptr<Regressor> make_regressor(const PlantSpec& spec) {
  if (spec.type == PlantSpec::Type::kPhantomOmni) return std::make_unique<PhantomOmniRegressor>();
  return std::make_unique<PlanarArmRegressor>(spec.dof(), spec.gravity);
}

VecP true_parameters(const PlantSpec& spec) {
  if (spec.type == PlantSpec::Type::kPhantomOmni) return PhantomOmniRegressor::true_parameters(spec.omni);
  return PlanarArmRegressor::true_parameters(PlanarArmModel(spec.links, spec.gravity));
}

bool reachable(const PlantSpec& spec, const VecX& x) {
  if (spec.type == PlantSpec::Type::kPhantomOmni) return OmniModel(spec.omni).inverse_kinematics(x).has_value();
  // Unbounded revolute joints reach the annulus from |2 l_longest - sum l| out to sum l about the
  // base; its edges are singular, so both are excluded.
  double total = 0.0, longest = 0.0;
  for (const PlanarLink& link : spec.links) {
    total += link.length;
    longest = std::max(longest, link.length);
  }
  const double r = x.norm();
  return r < total && r > 2.0 * longest - total;
}

std::unique_ptr<ArmDevice> make_device(const PlantSpec& spec, const ArmModel& model,
                                       const ArmState& initial, int substeps) {
  // Both types are simulated; a hardware type would return its backend here.
  return std::make_unique<SimulatedArm>(model, initial, substeps, spec.device);
}

}  // namespace tasksync
