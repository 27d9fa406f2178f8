#include "tasksync/scenario/plant_spec.hpp"

#include <algorithm>

namespace tasksync {

std::string PlantSpec::type_name() const {
  switch (type) {
    case Type::kPhantomOmni: return "phantom_omni";
    case Type::kUrdf: return "urdf";
    case Type::kPlanarArm: break;
  }
  return "planar_arm";
}

int PlantSpec::dof() const {
  switch (type) {
    case Type::kPhantomOmni: return 3;
    case Type::kUrdf: return urdf.chain.dof();
    case Type::kPlanarArm: break;
  }
  return static_cast<int>(links.size());
}

std::unique_ptr<ArmModel> make_model(const PlantSpec& spec) {
  switch (spec.type) {
    case PlantSpec::Type::kPhantomOmni: return std::make_unique<OmniModel>(spec.omni);
    case PlantSpec::Type::kUrdf: return std::make_unique<UrdfArmModel>(spec.urdf, spec.task);
    case PlantSpec::Type::kPlanarArm: break;
  }
  return std::make_unique<PlanarArmModel>(spec.links, spec.gravity);
}

std::unique_ptr<Regressor> make_regressor(const PlantSpec& spec) {
  switch (spec.type) {
    case PlantSpec::Type::kPhantomOmni: return std::make_unique<PhantomOmniRegressor>();
    case PlantSpec::Type::kUrdf:
      if (spec.urdf_regressor == PlantSpec::UrdfRegressor::kPlanarLumped) {
        return std::make_unique<PlanarArmRegressor>(spec.dof(), -spec.urdf.chain.gravity.y());
      }
      return std::make_unique<SerialChainRegressor>(spec.urdf.chain);
    case PlantSpec::Type::kPlanarArm: break;
  }
  return std::make_unique<PlanarArmRegressor>(spec.dof(), spec.gravity);
}

VecP true_parameters(const PlantSpec& spec) {
  switch (spec.type) {
    case PlantSpec::Type::kPhantomOmni: return PhantomOmniRegressor::true_parameters(spec.omni);
    case PlantSpec::Type::kUrdf:
      if (spec.urdf_regressor == PlantSpec::UrdfRegressor::kPlanarLumped) {
        return PlanarArmRegressor::parameters_from_chain(spec.urdf.chain);
      }
      return spec.urdf.chain.parameters();
    case PlantSpec::Type::kPlanarArm: break;
  }
  return PlanarArmRegressor::true_parameters(PlanarArmModel(spec.links, spec.gravity));
}

bool reachable(const PlantSpec& spec, const VecX& x) {
  switch (spec.type) {
    case PlantSpec::Type::kPhantomOmni: return OmniModel(spec.omni).inverse_kinematics(x).has_value();
    case PlantSpec::Type::kUrdf: return UrdfArmModel(spec.urdf, spec.task).inverse_kinematics(x).has_value();
    case PlantSpec::Type::kPlanarArm: break;
  }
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
  // Every type is simulated; a hardware type would return its backend here.
  return std::make_unique<SimulatedArm>(model, initial, substeps, spec.device);
}

}  // namespace tasksync
