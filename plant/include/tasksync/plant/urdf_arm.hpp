#pragma once
// An arm described by a URDF file: any serial chain of revolute and prismatic joints
// (docs/robots.md). Kinematics and forward dynamics from our own recursions over the SerialChain;
// M(q) and the bias from KDL over the chain kdl_parser builds, an independent route the tests
// hold both the forward dynamics and the controller's SerialChainRegressor against.

#include <memory>
#include <optional>

#include "tasksync/plant/arm_model.hpp"
#include "tasksync/plant/urdf_chain.hpp"

namespace tasksync {

class KdlReference;

/// Which coordinates of the tip point make the task space X.
enum class UrdfTask {
  kPosition,  ///< (x, y, z) in the root frame, m = 3
  kPlanar,    ///< (x, y) in the root frame, m = 2
};

/// The KDL solvers keep work buffers, so a model serves one thread.
class UrdfArmModel final : public ArmModel {
 public:
  /// @throws std::invalid_argument if the chain is empty or longer than kMaxDof.
  UrdfArmModel(UrdfChain chain, UrdfTask task);
  ~UrdfArmModel() override;

  const SerialChain& chain() const { return chain_.chain; }
  int dof() const override { return chain_.chain.dof(); }
  int task_dim() const override { return task_ == UrdfTask::kPosition ? 3 : 2; }
  JointLimits joint_limits() const override;

  VecX forward_kinematics(const VecQ& q) const override;
  MatXQ jacobian(const VecQ& q) const override;
  MatXQ jacobian_derivative(const VecQ& q, const VecQ& qdot) const override;
  void task_kinematics(const VecQ& q, const VecQ& qdot, VecX& x, MatXQ& j, MatXQ& j_dot) const override;
  /// Body k's frame origin (joint k's origin for a revolute joint) and the tip; column c <= k is
  /// z_c x (o_k - o_c) (revolute) or z_c (prismatic), its rate z_c' x (o_k - o_c) + z_c x (o_k' - o_c')
  /// or z_c', as for the tip.
  void chain_points(const VecQ& q, const VecQ& qdot, std::vector<ChainPoint>& points) const override;
  /// w = det(J J^T); dw/dq_k = 2 w tr((J J^T)^-1 J (dJ/dq_k)^T) with dJ/dq_k from the joint axes
  /// (the kinematic Hessian, e.g. Haviland & Corke 2023, "Manipulator differential kinematics
  /// II", eq. 8), and its exact rate from the axes' rates.
  double manipulability(const VecQ& q, const VecQ& qdot, VecQ& gradient,
                        VecQ& gradient_rate) const override;
  MatQQ mass_matrix(const VecQ& q) const override;
  VecQ bias_torque(const VecQ& q, const VecQ& qdot) const override;
  /// By the articulated-body algorithm over the SerialChain (Featherstone 2008, Table 7.1): O(n)
  /// and free of KDL's per-call set-up, for the RK4 plant; tests hold it against KDL's
  /// M^-1 (u - C qdot - g).
  VecQ forward_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& u) const override;

  /// Joint values inside the joint ranges that put the tip at x [m] to within 1e-6 m, by damped
  /// least squares from the mid-range configuration and from seeded random ones; nothing when
  /// none converges (x out of reach, or reachable only through a branch no start finds).
  std::optional<VecQ> inverse_kinematics(const VecX& x) const;

 private:
  UrdfChain chain_;
  UrdfTask task_;
  std::unique_ptr<KdlReference> kdl_;
};

}  // namespace tasksync
