#pragma once
// KDL as the trusted, independent reference for the arms' kinematics and dynamics. Tests and
// benchmarks hold the closed forms in this folder and the controller's regressors against it.

#include <kdl/chain.hpp>
#include <kdl/chaindynparam.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <memory>

#include "tasksync/plant/planar_arm.hpp"

namespace tasksync {

/// KDL chain of a planar arm: revolute joints about +Z, links along their local +X.
KDL::Chain make_kdl_chain(const PlanarArmModel& model);

/// Kinematics and dynamics of a chain evaluated by KDL's recursive solvers.
class KdlReference {
 public:
  /// @param gravity gravity vector [m/s^2] in the chain's base frame.
  KdlReference(KDL::Chain chain, const KDL::Vector& gravity);
  explicit KdlReference(const PlanarArmModel& model);

  int dof() const { return static_cast<int>(chain_.getNrOfJoints()); }
  /// Tip position [m], all three coordinates.
  Eigen::Vector3d tip_position(const VecQ& q);
  /// Linear part of the tip Jacobian, 3 x n.
  Eigen::Matrix<double, 3, Eigen::Dynamic> tip_jacobian(const VecQ& q);
  MatQQ mass_matrix(const VecQ& q);
  /// C(q, x) x for any joint-space vector x.
  VecQ coriolis(const VecQ& q, const VecQ& x);
  VecQ gravity(const VecQ& q);

 private:
  KDL::JntArray to_kdl(const VecQ& v) const;
  VecQ from_kdl(const KDL::JntArray& v) const;

  KDL::Chain chain_;
  std::unique_ptr<KDL::ChainDynParam> dynamics_;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk_;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac_;
};

}  // namespace tasksync
