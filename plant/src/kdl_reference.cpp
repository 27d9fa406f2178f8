#include "tasksync/plant/kdl_reference.hpp"

#include <kdl/jntspaceinertiamatrix.hpp>
#include <stdexcept>

namespace tasksync {

KDL::Chain make_kdl_chain(const PlanarArmModel& model) {
  KDL::Chain chain;
  for (const PlanarLink& link : model.links()) {
    // KDL expresses a segment's inertia in its tip frame: the centre of mass sits l/2 back.
    const KDL::RigidBodyInertia inertia(link.mass, KDL::Vector(-0.5 * link.length, 0.0, 0.0),
                                        KDL::RotationalInertia(0.0, 0.0, link.inertia, 0, 0, 0));
    chain.addSegment(KDL::Segment(KDL::Joint(KDL::Joint::RotZ),
                                  KDL::Frame(KDL::Vector(link.length, 0.0, 0.0)), inertia));
  }
  return chain;
}

KdlReference::KdlReference(KDL::Chain chain, const KDL::Vector& gravity)
    : chain_(std::move(chain)),
      dynamics_(std::make_unique<KDL::ChainDynParam>(chain_, gravity)),
      fk_(std::make_unique<KDL::ChainFkSolverPos_recursive>(chain_)),
      jac_(std::make_unique<KDL::ChainJntToJacSolver>(chain_)) {}

KdlReference::KdlReference(const PlanarArmModel& model)
    : KdlReference(make_kdl_chain(model), KDL::Vector(0.0, -model.gravity(), 0.0)) {}

KDL::JntArray KdlReference::to_kdl(const VecQ& v) const {
  if (v.size() != dof()) throw std::invalid_argument("KdlReference: joint vector size mismatch");
  KDL::JntArray out(dof());
  for (int i = 0; i < dof(); ++i) out(i) = v[i];
  return out;
}

VecQ KdlReference::from_kdl(const KDL::JntArray& v) const {
  VecQ out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = v(i);
  return out;
}

Eigen::Vector3d KdlReference::tip_position(const VecQ& q) {
  KDL::Frame tip;
  if (fk_->JntToCart(to_kdl(q), tip) < 0) throw std::runtime_error("KDL JntToCart failed");
  return {tip.p.x(), tip.p.y(), tip.p.z()};
}

Eigen::Matrix<double, 3, Eigen::Dynamic> KdlReference::tip_jacobian(const VecQ& q) {
  KDL::Jacobian jac(dof());
  if (jac_->JntToJac(to_kdl(q), jac) < 0) throw std::runtime_error("KDL JntToJac failed");
  return jac.data.topRows<3>();
}

MatQQ KdlReference::mass_matrix(const VecQ& q) {
  KDL::JntSpaceInertiaMatrix m(dof());
  if (dynamics_->JntToMass(to_kdl(q), m) < 0) throw std::runtime_error("KDL JntToMass failed");
  return m.data;
}

VecQ KdlReference::coriolis(const VecQ& q, const VecQ& x) {
  KDL::JntArray out(dof());
  if (dynamics_->JntToCoriolis(to_kdl(q), to_kdl(x), out) < 0) {
    throw std::runtime_error("KDL JntToCoriolis failed");
  }
  return from_kdl(out);
}

VecQ KdlReference::gravity(const VecQ& q) {
  KDL::JntArray out(dof());
  if (dynamics_->JntToGravity(to_kdl(q), out) < 0) throw std::runtime_error("KDL JntToGravity failed");
  return from_kdl(out);
}

}  // namespace tasksync
