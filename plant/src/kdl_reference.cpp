#include "tasksync/plant/kdl_reference.hpp"

#include <cassert>
#include <kdl/jntspaceinertiamatrix.hpp>

namespace tasksync {

namespace {
/// KDL's solvers fail only on arrays of the wrong size or a chain changed after they were made;
/// the work arrays are sized from the chain this object owns, so a failure is a programming error.
void expect_success([[maybe_unused]] int kdl_status) { assert(kdl_status >= 0); }
}  // namespace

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

KDL::Chain make_kdl_chain(const OmniParameters& p) {
  using KDL::Joint, KDL::Frame, KDL::Vector, KDL::RotationalInertia, KDL::RigidBodyInertia;
  const Vector yaw_axis(0.0, 1.0, 0.0), pitch_axis(-1.0, 0.0, 0.0), origin = Vector::Zero();
  KDL::Chain chain;
  // Turret: only its inertia about the yaw axis matters (its mass sits on the axis).
  chain.addSegment(KDL::Segment(Joint("yaw", origin, yaw_axis, Joint::RotAxis), Frame::Identity(),
                                RigidBodyInertia(0.0, origin, RotationalInertia(0.0, p.turret_inertia, 0.0, 0, 0, 0))));
  // Upper arm along local +z; in its tip frame the centre of mass sits l1/2 back. Axes: x pitch,
  // y transverse, z axial.
  chain.addSegment(KDL::Segment(
      Joint("shoulder", origin, pitch_axis, Joint::RotAxis), Frame(Vector(0.0, 0.0, p.l1)),
      RigidBodyInertia(p.m2, Vector(0.0, 0.0, -0.5 * p.l1),
                       RotationalInertia(p.upper_pitch, p.upper_transverse, p.upper_axial, 0, 0, 0))));
  // Lower arm along local -y, perpendicular to the upper arm at q3 = 0. Axes: x pitch, y axial,
  // z transverse.
  chain.addSegment(KDL::Segment(
      Joint("elbow", origin, pitch_axis, Joint::RotAxis), Frame(Vector(0.0, -p.l2, 0.0)),
      RigidBodyInertia(p.m3, Vector(0.0, 0.5 * p.l2, 0.0),
                       RotationalInertia(p.lower_pitch, p.lower_axial, p.lower_transverse, 0, 0, 0))));
  return chain;
}

KdlReference::KdlReference(KDL::Chain chain, const KDL::Vector& gravity)
    : chain_(std::move(chain)),
      dynamics_(std::make_unique<KDL::ChainDynParam>(chain_, gravity)),
      fk_(std::make_unique<KDL::ChainFkSolverPos_recursive>(chain_)),
      jac_(std::make_unique<KDL::ChainJntToJacSolver>(chain_)),
      rne_(std::make_unique<KDL::ChainIdSolver_RNE>(chain_, gravity)),
      q_(chain_.getNrOfJoints()),
      x_(chain_.getNrOfJoints()),
      a_(chain_.getNrOfJoints()),
      out_(chain_.getNrOfJoints()),
      no_external_forces_(chain_.getNrOfSegments(), KDL::Wrench::Zero()),
      mass_(chain_.getNrOfJoints()) {}

KdlReference::KdlReference(const PlanarArmModel& model)
    : KdlReference(make_kdl_chain(model), KDL::Vector(0.0, -model.gravity(), 0.0)) {}

KdlReference::KdlReference(const OmniParameters& omni)
    : KdlReference(make_kdl_chain(omni), KDL::Vector(0.0, -omni.gravity, 0.0)) {}

void KdlReference::to_kdl(const VecQ& v, KDL::JntArray& out) const {
  assert(v.size() == dof());
  for (int i = 0; i < dof(); ++i) out(i) = v[i];
}

VecQ KdlReference::from_kdl(const KDL::JntArray& v) const {
  VecQ out(dof());
  for (int i = 0; i < dof(); ++i) out[i] = v(i);
  return out;
}

Eigen::Vector3d KdlReference::tip_position(const VecQ& q) {
  KDL::Frame tip;
  to_kdl(q, q_);
  expect_success(fk_->JntToCart(q_, tip));
  return {tip.p.x(), tip.p.y(), tip.p.z()};
}

Eigen::Matrix<double, 3, Eigen::Dynamic> KdlReference::tip_jacobian(const VecQ& q) {
  KDL::Jacobian jac(dof());
  to_kdl(q, q_);
  expect_success(jac_->JntToJac(q_, jac));
  return jac.data.topRows<3>();
}

MatQQ KdlReference::mass_matrix(const VecQ& q) {
  to_kdl(q, q_);
  expect_success(dynamics_->JntToMass(q_, mass_));
  return mass_.data;
}

VecQ KdlReference::coriolis(const VecQ& q, const VecQ& x) {
  to_kdl(q, q_);
  to_kdl(x, x_);
  expect_success(dynamics_->JntToCoriolis(q_, x_, out_));
  return from_kdl(out_);
}

VecQ KdlReference::gravity(const VecQ& q) {
  to_kdl(q, q_);
  expect_success(dynamics_->JntToGravity(q_, out_));
  return from_kdl(out_);
}

VecQ KdlReference::inverse_dynamics(const VecQ& q, const VecQ& qdot, const VecQ& qddot) {
  to_kdl(q, q_);
  to_kdl(qdot, x_);
  to_kdl(qddot, a_);
  expect_success(rne_->CartToJnt(q_, x_, a_, no_external_forces_, out_));
  return from_kdl(out_);
}

}  // namespace tasksync
