#pragma once
// The one boundary to urdfdom and kdl_parser (STYLE 5): a URDF file becomes a SerialChain for our
// own kinematics and regressor, and, by kdl_parser's independent route, a KDL chain for the
// ground-truth dynamics.

#include <cstddef>
#include <cstdint>
#include <kdl/chain.hpp>
#include <string>

#include "tasksync/plant/serial_chain.hpp"

namespace tasksync {

struct UrdfChain {
  SerialChain chain;
  KDL::Chain kdl;  ///< root to tip as kdl_parser builds it (fixed joints kept as segments)
};

/// The most bytes a URDF file may have: the shipped robots have 1 to 5 kB, a whole robot with
/// hands and sensors a few hundred; a file of junk is refused before urdfdom reads it.
inline constexpr std::uintmax_t kMaxUrdfFileBytes = 1 << 20;
/// The most elements a URDF may nest: TinyXML, which urdfdom parses with, recurses once per
/// level (a few thousand levels exhaust the stack); a URDF nests 5 (robot, link, visual,
/// geometry, mesh).
inline constexpr int kMaxUrdfDepth = 32;
/// The most <link> and the most <joint> elements a URDF may have: the walks over them (the tree
/// check, kdl_parser's recursion from the root) grow with them; a humanoid with hands has about
/// 100, and a chain uses at most kMaxDof moving joints of them.
inline constexpr std::size_t kMaxUrdfLinks = 1000;
inline constexpr std::size_t kMaxUrdfJoints = 1000;

/// Loads the chain from link `root` to link `tip` of the URDF file `file`.
/// @param gravity [m/s^2] in the root frame.
/// @throws std::invalid_argument naming the file and the element when the file is not a regular
///         file, is larger than kMaxUrdfFileBytes, nests elements deeper than kMaxUrdfDepth, has
///         more than kMaxUrdfLinks links or kMaxUrdfJoints joints, does not parse
///         or urdfdom reports an error while parsing it, a link has two parents or is on a joint
///         loop, a number on the chain is not finite, a link's <inertial> is no rigid body's
///         (docs/robots.md), a link is missing or is not below `root`, a joint on the chain is
///         neither revolute, continuous, prismatic nor fixed, the chain has no moving joint or
///         more than kMaxDof, a moving body has no <inertial>, or a joint moves no mass or
///         inertia of its own (M(q) singular: nothing for the regressor to identify there).
UrdfChain load_urdf_chain(const std::string& file, const std::string& root, const std::string& tip,
                          const Eigen::Vector3d& gravity);

}  // namespace tasksync
