#pragma once
// Which plant an agent drives, as the scenario's `plant` block describes it, and the one place
// that turns that description into a model, its regressor and a device. A hardware backend is
// added here as one more PlantSpec::Type (docs/omni.md, "Hardware").

#include <memory>
#include <string>
#include <vector>

#include "tasksync/control/regressor.hpp"
#include "tasksync/plant/simulated_arm.hpp"
#include "tasksync/plant/omni.hpp"
#include "tasksync/plant/planar_arm.hpp"
#include "tasksync/plant/urdf_arm.hpp"

namespace tasksync {

struct PlantSpec {
  enum class Type { kPlanarArm, kPhantomOmni, kUrdf };
  Type type = Type::kPlanarArm;
  std::vector<PlanarLink> links;  ///< planar_arm: the links
  double gravity = 9.8;           ///< planar_arm: [m/s^2]
  OmniParameters omni;            ///< phantom_omni: the device's physical description
  UrdfChain urdf;                 ///< urdf: the chain from `root` to `tip`, gravity in its root frame
  UrdfTask task = UrdfTask::kPosition;  ///< urdf: which tip coordinates make X
  /// urdf: the generic SerialChainRegressor, or the PlanarArmRegressor of a chain that is a planar
  /// arm (Theta = P Theta_std; the cross-check of docs/robots.md, "Cross-check against Table I").
  enum class UrdfRegressor { kSerialChain, kPlanarLumped };
  UrdfRegressor urdf_regressor = UrdfRegressor::kSerialChain;
  DeviceEffects device;           ///< any simulated plant: saturation, friction, sensors

  /// The scenario's name of the type: "planar_arm", "phantom_omni" or "urdf".
  std::string type_name() const;
  int dof() const;
};

/// The plant's kinematic and ground-truth model.
std::unique_ptr<ArmModel> make_model(const PlantSpec& spec);
/// The regressor that parametrizes this plant's dynamics (paper eq. 3).
std::unique_ptr<Regressor> make_regressor(const PlantSpec& spec);
/// The plant's true Theta in its regressor's layout.
VecP true_parameters(const PlantSpec& spec);
/// Whether the plant can put its end effector at x [m] within its joint ranges: a planar arm
/// (unbounded joints) strictly inside the annulus its links sweep; an Omni or a URDF arm by inverse
/// kinematics.
bool reachable(const PlantSpec& spec, const VecX& x);
/// The device the agent's servo loop drives, starting at `initial`; `model` must outlive it.
std::unique_ptr<ArmDevice> make_device(const PlantSpec& spec, const ArmModel& model,
                                       const ArmState& initial, int substeps);

}  // namespace tasksync
