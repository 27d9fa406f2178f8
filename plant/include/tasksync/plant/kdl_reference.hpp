#pragma once
// KDL as the trusted, independent reference for the arms' kinematics and dynamics. Tests and
// benchmarks hold the closed forms in this folder and the controller's regressors against it.

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jntspaceinertiamatrix.hpp>
#include <memory>

#include "tasksync/plant/omni.hpp"
#include "tasksync/plant/planar_arm.hpp"

namespace tasksync {

/// KDL chain of a planar arm: revolute joints about +Z, links along their local +X.
KDL::Chain make_kdl_chain(const PlanarArmModel& model);
/// KDL chain of an Omni in its device frame (OmniModel): yaw about +y, shoulder and elbow about
/// -x, each arm along its local +z, every inertia from OmniParameters.
KDL::Chain make_kdl_chain(const OmniParameters& omni);

/// Kinematics and dynamics of a chain evaluated by KDL's recursive solvers. Work arrays are
/// sized once, so the dynamics calls do not allocate; one object serves one thread. Joint vectors
/// have size dof() (asserted, as in ArmModel).
class KdlReference {
 public:
  /// @param gravity gravity vector [m/s^2] in the chain's base frame.
  KdlReference(KDL::Chain chain, const KDL::Vector& gravity);
  explicit KdlReference(const PlanarArmModel& model);
  explicit KdlReference(const OmniParameters& omni);

  int dof() const { return static_cast<int>(chain_.getNrOfJoints()); }
  /// Tip position [m], all three coordinates.
  Eigen::Vector3d tip_position(const VecQ& q);
  /// Linear part of the tip Jacobian, 3 x n.
  Eigen::Matrix<double, 3, Eigen::Dynamic> tip_jacobian(const VecQ& q);
  MatQQ mass_matrix(const VecQ& q);
  /// C(q, x) x for any joint-space vector x.
  VecQ coriolis(const VecQ& q, const VecQ& x);
  VecQ gravity(const VecQ& q);
  /// M(q) qddot + C(q, qdot) qdot + g(q) by one recursive Newton-Euler pass.
  VecQ inverse_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& qddot);

 private:
  void to_kdl(const VecQ& v, KDL::JntArray& out) const;
  VecQ from_kdl(const KDL::JntArray& v) const;

  KDL::Chain chain_;
  std::unique_ptr<KDL::ChainDynParam> dynamics_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_;
  std::unique_ptr<KDL::ChainIdSolver_RNE> rne_;
  KDL::JntArray q_, x_, a_, out_;
  KDL::Wrenches no_external_forces_;
  KDL::JntSpaceInertiaMatrix mass_;
};

}  // namespace tasksync
