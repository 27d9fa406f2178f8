#pragma once
// The SensAble PHANToM Omni of the paper's experiment (Section V.B) with its stylus removed and
// the two gimbal joints fixed: a 3-joint arm (base yaw, shoulder, elbow) in a 3-D task space.
// Units inside tasksync are SI (m, kg, s, rad, N m); a device backend converts the device API's
// millimetres and mN m at its edge (docs/omni.md).

#include <memory>
#include <optional>

#include "tasksync/plant/arm_model.hpp"

namespace tasksync {

class KdlReference;

/// Physical description of one Omni. No identification of the Omni's masses is published: the
/// values are plausible choices, each with its source in docs/omni.md, and this is the one place
/// that holds them.
struct OmniParameters {
  double l1 = 0.13335;  ///< upper arm, shoulder to elbow [m] (Silva et al. 2009: 133.35 mm)
  double l2 = 0.13335;  ///< lower arm, elbow to the fixed gimbal centre [m] (same source)
  double m2 = 0.035;    ///< upper arm mass [kg], centre of mass at l1/2 (CHOICE)
  double m3 = 0.065;    ///< lower arm + fixed gimbal mass [kg], centre at l2/2 (CHOICE)
  /// Turret (everything that turns with joint 1 alone) about the vertical axis [kg m^2] (CHOICE).
  double turret_inertia = 2.0e-4;
  // Principal inertias of each arm about its centre of mass [kg m^2]: `axial` along the arm,
  // `transverse` perpendicular to it in the arm's vertical plane, `pitch` about the joint axis.
  // CHOICE: thin rods, m l^2 / 12 across, a tube of radius ~5 mm along.
  double upper_axial = 4.4e-7, upper_transverse = 5.2e-5, upper_pitch = 5.2e-5;
  double lower_axial = 8.1e-7, lower_transverse = 9.6e-5, lower_pitch = 9.6e-5;
  double gravity = 9.8;  ///< [m/s^2], along -y
  /// Joint ranges [rad] of the relative angles q (CHOICE, after the device's mechanical stops).
  double q1_min = -1.0, q1_max = 1.0;
  double q2_min = -0.2, q2_max = 2.3;
  double q3_min = -1.4, q3_max = 0.9;
};

/// Omni kinematics in the device frame: origin where the yaw axis meets the shoulder axis, y up
/// (the yaw axis), z towards the user (the arm's heading at q1 = 0), x = y cross z. Joint angles:
/// q1 yaw about +y; q2 the upper arm's elevation above the horizontal; q3 the elbow, relative,
/// zero with the arms perpendicular (the device's home pose: upper arm up, lower arm level).
/// With rho = l1 cos q2 + l2 sin(q2 + q3) the horizontal reach,
///   X = (rho sin q1, l1 sin q2 - l2 cos(q2 + q3), rho cos q1).
/// (The device API's third angle is the lower arm's absolute pitch q2 + q3 - pi/2 from the
/// horizontal; a hardware backend converts.)
///
/// Ground-truth dynamics come from a KDL chain built from OmniParameters: this route shares
/// nothing with the controller's closed-form regressor (PhantomOmniRegressor). The KDL solvers
/// keep work buffers, so a model serves one thread.
class OmniModel final : public ArmModel {
 public:
  /// @throws std::invalid_argument when a length, mass or inertia is not positive and finite or a
  ///         joint range is empty.
  explicit OmniModel(OmniParameters parameters = {});
  ~OmniModel() override;

  const OmniParameters& parameters() const { return parameters_; }
  int dof() const override { return 3; }
  int task_dim() const override { return 3; }
  JointLimits joint_limits() const override;

  VecX forward_kinematics(const VecQ& q) const override;
  MatXQ jacobian(const VecQ& q) const override;
  MatXQ jacobian_derivative(const VecQ& q, const VecQ& qdot) const override;
  /// w = det(J)^2 = (l1 l2 rho cos q3)^2, with its exact gradient and rate.
  double manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                        VecQ& gradient_rate) const override;
  MatQQ mass_matrix(const VecQ& q) const override;
  VecQ bias_torque(const VecQ& q, const VecQ& qdot) const override;

  /// Joint angles that put the end effector at x [m] inside the joint ranges (the branch with the
  /// tip in front of the yaw axis, rho > 0, and |q3| < pi/2), or nothing when x is out of reach or the joints would leave their range.
  std::optional<VecQ> inverse_kinematics(const VecX& x) const;

 private:
  OmniParameters parameters_;
  std::unique_ptr<KdlReference> kdl_;
};

}  // namespace tasksync
