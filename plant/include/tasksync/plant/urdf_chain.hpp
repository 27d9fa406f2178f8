#pragma once
// The one boundary to urdfdom and kdl_parser (STYLE 5): a URDF file becomes a SerialChain for our
// own kinematics and regressor, and, by kdl_parser's independent route, a KDL chain for the
// ground-truth dynamics.

#include <kdl/chain.hpp>
#include <string>

#include "tasksync/plant/serial_chain.hpp"

namespace tasksync {

struct UrdfChain {
  SerialChain chain;
  KDL::Chain kdl;  ///< root to tip as kdl_parser builds it (fixed joints kept as segments)
};

/// Loads the chain from link `root` to link `tip` of the URDF file `file`.
/// @param gravity [m/s^2] in the root frame.
/// @throws std::invalid_argument naming the file and the element when the file does not parse
///         or urdfdom reports an error while parsing it, a link has two parents or is on a joint
///         loop, a number on the chain is not finite, a link's <inertial> is no rigid body's
///         (docs/robots.md), a link is missing or is not below `root`, a joint on the chain is
///         neither revolute, continuous, prismatic nor fixed, the chain has no moving joint or
///         more than kMaxDof, a moving body has no <inertial>, or a joint moves no mass or
///         inertia of its own (M(q) singular: nothing for the regressor to identify there).
UrdfChain load_urdf_chain(const std::string& file, const std::string& root, const std::string& tip,
                          const Eigen::Vector3d& gravity);

}  // namespace tasksync
