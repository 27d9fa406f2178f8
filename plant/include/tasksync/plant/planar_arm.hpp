#pragma once
// Planar n-link revolute arm moving in the X-Y plane, gravity along -Y.

#include <vector>

#include "tasksync/plant/arm_model.hpp"

namespace tasksync {

/// Physical description of one link.
struct PlanarLink {
  double length;   ///< l [m]
  double mass;     ///< m [kg], concentrated at half the length
  double inertia;  ///< I about the centre of mass, perpendicular to the plane [kg m^2]
};

/// Planar arm with relative joint angles q (q_1 from the +X axis, q_j from link j-1), end effector
/// at the tip of the last link, task space X = (x, y) [m].
///
/// Ground-truth dynamics are computed link by link from the centre-of-mass Jacobians
/// (M = sum_k m_k Jc_k^T Jc_k + I_k jw_k jw_k^T, and the bias from the centripetal accelerations
/// of each centre of mass). This route shares nothing with the controller's regressor, which is
/// built from lumped parameters; tests hold both against KDL.
class PlanarArmModel final : public ArmModel {
 public:
  /// @throws std::invalid_argument when there are no links, more than kMaxDof, or a length, mass
  ///         or inertia is not positive and finite.
  explicit PlanarArmModel(std::vector<PlanarLink> links, double gravity = 9.8);

  int dof() const override { return static_cast<int>(links_.size()); }
  int task_dim() const override { return 2; }
  const std::vector<PlanarLink>& links() const { return links_; }
  double gravity() const { return gravity_; }

  VecX forward_kinematics(const VecQ& q) const override;
  MatXQ jacobian(const VecQ& q) const override;
  MatXQ jacobian_derivative(const VecQ& q, const VecQ& qdot) const override;
  void chain_points(const VecQ& q, const VecQ& qdot, std::vector<ChainPoint>& points) const override;
  double manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                        VecQ& gradient_rate) const override;
  MatQQ mass_matrix(const VecQ& q) const override;
  VecQ bias_torque(const VecQ& q, const VecQ& qdot) const override;
  VecQ forward_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& u) const override;

 private:
  /// M(q) and/or C(q, qdot) qdot + g(q), whichever pointer is set (qdot needed for the bias).
  void dynamics(const VecQ& q, const VecQ* qdot, MatQQ* mass, VecQ* bias) const;

  std::vector<PlanarLink> links_;
  double gravity_;
};

}  // namespace tasksync
