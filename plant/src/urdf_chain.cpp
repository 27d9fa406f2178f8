#include "tasksync/plant/urdf_chain.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <console_bridge/console.h>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <urdf_parser/urdf_parser.h>

#include "tasksync/log/log.hpp"
#include "tasksync/plant/spatial.hpp"

namespace tasksync {
namespace {

using Eigen::Matrix3d, Eigen::Vector3d, spatial::skew;

/// A rigid transform: frame axes and origin in the enclosing frame.
struct Pose {
  Matrix3d rotation = Matrix3d::Identity();
  Vector3d origin = Vector3d::Zero();
  Pose then(const Pose& inner) const { return {rotation * inner.rotation, rotation * inner.origin + origin}; }
};

Pose to_pose(const urdf::Pose& p) {
  const Eigen::Quaterniond q(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z);
  return {q.normalized().toRotationMatrix(), Vector3d(p.position.x, p.position.y, p.position.z)};
}

/// pi of mass m with centre c and inertia I_c about the centre, all in one frame: I_o = I_c +
/// m (c^T c 1 - c c^T) (parallel axes).
InertialParameters from_centroidal(double m, const Vector3d& c, const Matrix3d& inertia_c) {
  const Matrix3d i_o = inertia_c - m * skew(c) * skew(c);
  InertialParameters pi;
  pi << m, m * c, i_o(0, 0), i_o(0, 1), i_o(0, 2), i_o(1, 1), i_o(1, 2), i_o(2, 2);
  return pi;
}

Matrix3d rotational(const InertialParameters& pi) {
  Matrix3d i;
  i << pi[4], pi[5], pi[6], pi[5], pi[7], pi[8], pi[6], pi[8], pi[9];
  return i;
}

/// Inertia about the centre of mass, I_c = I_o + h x h x / m (I_o itself when massless).
Matrix3d centroidal_inertia(const InertialParameters& pi) {
  const Vector3d h = pi.segment<3>(1);
  return pi[0] > 0.0 ? Matrix3d(rotational(pi) + skew(h) * skew(h) / pi[0]) : rotational(pi);
}

/// pi expressed in a frame where pi's own frame has pose `pose`.
InertialParameters transformed(const InertialParameters& pi, const Pose& pose) {
  const double m = pi[0];
  const Vector3d c = m > 0.0 ? Vector3d(pi.segment<3>(1) / m) : Vector3d::Zero();
  return from_centroidal(m, pose.rotation * c + pose.origin,
                         pose.rotation * centroidal_inertia(pi) * pose.rotation.transpose());
}

/// The link's <inertial> as pi about the link frame's origin, in link axes (zero if absent).
InertialParameters link_parameters(const urdf::Link& link) {
  if (!link.inertial) return InertialParameters::Zero();
  const urdf::Inertial& in = *link.inertial;
  Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  return transformed(from_centroidal(in.mass, Vector3d::Zero(), inertia), to_pose(in.origin));
}

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw std::invalid_argument(file + ": " + what);
}

std::string number(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

void expect_finite(const std::string& file, const std::string& where, const std::string& name, double value) {
  if (!std::isfinite(value)) fail(file, where + ": " + name + " = " + number(value) + ": expected a finite number");
}

void check_origin(const std::string& file, const std::string& where, const urdf::Pose& pose) {
  const urdf::Vector3& p = pose.position;
  for (const auto& [name, value] : {std::pair{"x", p.x}, {"y", p.y}, {"z", p.z}}) {
    expect_finite(file, where, std::string("origin ") + name, value);
  }
  const urdf::Rotation& r = pose.rotation;  // rpy, as urdfdom keeps it
  for (const double value : {r.x, r.y, r.z, r.w}) expect_finite(file, where, "origin rpy", value);
}

/// A link's <inertial> as a rigid body can have it: finite, mass >= 0, the inertia about the centre
/// of mass positive semi-definite and, with mass, its principal moments each at most the sum of
/// the other two. Exempt from the last: a massless link (PUMA 560's link 1) and an inertia about
/// one axis only (Table I's planar links, only I_zz given), which stand for the one moment that acts.
void check_inertial(const std::string& file, const urdf::Link& link) {
  if (!link.inertial) return;
  const urdf::Inertial& in = *link.inertial;
  const std::string where = "link '" + link.name + "': inertial";
  check_origin(file, where, in.origin);
  for (const auto& [name, value] : {std::pair{"mass", in.mass}, {"ixx", in.ixx}, {"ixy", in.ixy}, {"ixz", in.ixz},
                                    {"iyy", in.iyy}, {"iyz", in.iyz}, {"izz", in.izz}}) {
    expect_finite(file, where, name, value);
  }
  if (in.mass < 0.0) fail(file, where + ": mass = " + number(in.mass) + ": expected >= 0");
  Matrix3d inertia;
  inertia << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
  const Vector3d moments =  // ascending
      Eigen::SelfAdjointEigenSolver<Matrix3d>(inertia, Eigen::EigenvaluesOnly).eigenvalues();
  const double tolerance = 1e-9 * moments.cwiseAbs().maxCoeff();
  const std::string listed =
      " (principal moments " + number(moments[0]) + ", " + number(moments[1]) + ", " + number(moments[2]) + ")";
  if (moments[0] < -tolerance) fail(file, where + ": inertia is not positive semi-definite" + listed);
  if (in.mass > 0.0 && moments[1] > tolerance && moments[0] + moments[1] < moments[2] - tolerance) {
    fail(file, where + ": inertia breaks the triangle inequality" + listed + ": no rigid body has it");
  }
}

/// The file's text, refused before it is parsed when it is no regular file (a device or a FIFO
/// would be read for ever), too large, or nested too deep for TinyXML's recursion.
std::string read_urdf(const std::string& file) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) fail(file, "cannot read the file");
  if (!std::filesystem::is_regular_file(status)) fail(file, "cannot read the file: not a regular file");
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (error) fail(file, "cannot read the file");
  if (bytes > kMaxUrdfFileBytes) {
    fail(file, std::to_string(bytes) + " bytes, more than the " + std::to_string(kMaxUrdfFileBytes) +
                   " a URDF file may have");
  }
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) fail(file, "cannot read the file");
  return text.str();
}

/// The deepest element nesting of an XML text, counted as TinyXML descends: each start tag that
/// is not empty (`<a>`, not `<a/>`) one level down until its end tag; comments, CDATA,
/// declarations and quoted attribute values skipped. Stops counting past `limit`.
int nesting_depth(const std::string& xml, int limit) {
  int depth = 0, deepest = 0;
  const auto skip_past = [&](std::size_t from, const char* end) {
    const std::size_t at = xml.find(end, from);
    return at == std::string::npos ? xml.size() : at + std::strlen(end);
  };
  for (std::size_t i = xml.find('<'); i < xml.size() && deepest <= limit; i = xml.find('<', i)) {
    if (xml.compare(i, 4, "<!--") == 0) {
      i = skip_past(i + 4, "-->");
    } else if (xml.compare(i, 9, "<![CDATA[") == 0) {
      i = skip_past(i + 9, "]]>");
    } else if (xml.compare(i, 2, "<?") == 0 || xml.compare(i, 2, "<!") == 0) {
      i = skip_past(i + 2, ">");
    } else if (xml.compare(i, 2, "</") == 0) {
      depth = std::max(0, depth - 1);
      i = skip_past(i + 2, ">");
    } else {
      char quote = 0;
      std::size_t k = i + 1;
      for (; k < xml.size() && (quote || xml[k] != '>'); ++k) {
        if (quote ? xml[k] == quote : xml[k] == '"' || xml[k] == '\'') quote = quote ? 0 : xml[k];
      }
      if (k < xml.size() && xml[k - 1] != '/') deepest = std::max(deepest, ++depth);
      i = k + 1;
    }
  }
  return deepest;
}

/// urdfdom's console_bridge messages while it parses one file: warnings and below in tasksync's
/// log format, errors kept for the refusal (urdfdom 3 logs a bad <inertial> and keeps the link
/// with zeros in it, so its errors are the only sign).
class UrdfdomLog final : public console_bridge::OutputHandler {
 public:
  UrdfdomLog() : previous_level_(console_bridge::getLogLevel()) {
    static constexpr console_bridge::LogLevel kLevels[] = {
        console_bridge::CONSOLE_BRIDGE_LOG_ERROR, console_bridge::CONSOLE_BRIDGE_LOG_WARN,
        console_bridge::CONSOLE_BRIDGE_LOG_INFO, console_bridge::CONSOLE_BRIDGE_LOG_DEBUG};
    console_bridge::setLogLevel(kLevels[static_cast<int>(log::level())]);
    console_bridge::useOutputHandler(this);
  }
  ~UrdfdomLog() override {
    console_bridge::restorePreviousOutputHandler();
    console_bridge::setLogLevel(previous_level_);
  }
  UrdfdomLog(const UrdfdomLog&) = delete;
  UrdfdomLog& operator=(const UrdfdomLog&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    std::string line = text;  // one line each, as every tasksync log line
    for (char& c : line) c = c == '\n' ? ' ' : c;
    while (!line.empty() && line.back() == ' ') line.pop_back();
    switch (level) {
      case console_bridge::CONSOLE_BRIDGE_LOG_ERROR:
        errors_ += (errors_.empty() ? "" : "; ") + line;
        break;
      case console_bridge::CONSOLE_BRIDGE_LOG_WARN:
        log::warn("urdfdom: " + line);
        break;
      case console_bridge::CONSOLE_BRIDGE_LOG_INFO:
        log::info("urdfdom: " + line);
        break;
      default:
        log::debug("urdfdom: " + line);
    }
  }
  /// The errors reported so far, "; " between them ("" if none).
  const std::string& errors() const { return errors_; }

 private:
  console_bridge::LogLevel previous_level_;
  std::string errors_;
};

/// urdfdom keeps the last of two joints naming the same child and looks for no loop, so either
/// would send the walk to the root (and kdl_parser's recursion) round for ever: refuse them.
void check_tree(const urdf::ModelInterface& model, const std::string& file) {
  std::map<std::string, std::string> joint_to;  // link -> the joint it is the child of
  std::multimap<std::string, std::string> children;
  for (const auto& [name, joint] : model.joints_) {
    const auto [first, fresh] = joint_to.emplace(joint->child_link_name, name);
    if (!fresh) {
      fail(file, "link '" + joint->child_link_name + "': child of two joints ('" + first->second + "' and '" + name +
                     "'): a URDF is a tree");
    }
    children.emplace(joint->parent_link_name, joint->child_link_name);
  }
  // Every link but the root has one parent now: those the root does not reach are on a loop or
  // below one.
  std::set<std::string> reached{model.getRoot()->name};
  for (std::vector<std::string> next{model.getRoot()->name}; !next.empty();) {
    const std::string link = next.back();
    next.pop_back();
    for (auto [c, end] = children.equal_range(link); c != end; ++c) {
      if (reached.insert(c->second).second) next.push_back(c->second);
    }
  }
  const auto parent = [&](const std::string& link) { return model.getJoint(joint_to.at(link))->parent_link_name; };
  for (const auto& [name, unused] : model.links_) {
    if (reached.count(name)) continue;
    std::string link = name;  // as many steps up as there are links end on the loop
    for (std::size_t step = 0; step < model.links_.size(); ++step) link = parent(link);
    std::string loop = "'" + link + "'";
    for (std::string l = parent(link); l != link; l = parent(l)) loop += " -> '" + l + "'";
    fail(file, "link '" + link + "': on a joint loop (" + loop + " -> '" + link + "'): a URDF is a tree");
  }
}

/// urdfdom's model, cut apart when it goes: each link holds its children by shared_ptr, so a joint
/// whose child is its own parent (or any loop) kept its links alive for ever (LeakSanitizer, under
/// the URDF fuzz target).
class ParsedModel {
 public:
  explicit ParsedModel(urdf::ModelInterfaceSharedPtr model) : model_(std::move(model)) {}
  ~ParsedModel() {
    if (!model_) return;
    for (const auto& [name, link] : model_->links_) {
      link->child_links.clear();
      link->child_joints.clear();
    }
  }
  ParsedModel(const ParsedModel&) = delete;
  ParsedModel& operator=(const ParsedModel&) = delete;
  const urdf::ModelInterfaceSharedPtr& operator->() const { return model_; }
  const urdf::ModelInterface& operator*() const { return *model_; }
  explicit operator bool() const { return model_ != nullptr; }

 private:
  urdf::ModelInterfaceSharedPtr model_;
};

/// The joints from `root` down to `tip`, in that order.
std::vector<urdf::JointConstSharedPtr> path_to(const urdf::ModelInterface& model, const std::string& file,
                                               const std::string& root, const std::string& tip) {
  for (const std::string& name : {root, tip}) {
    if (!model.getLink(name)) fail(file, "link '" + name + "': no such <link>");
  }
  std::vector<urdf::JointConstSharedPtr> joints;  // ends: check_tree has ruled out loops
  for (urdf::LinkConstSharedPtr link = model.getLink(tip); link->name != root; link = link->getParent()) {
    if (!link->parent_joint) fail(file, "link '" + tip + "' is not below link '" + root + "'");
    joints.insert(joints.begin(), link->parent_joint);
  }
  return joints;
}

void check_body(const std::string& file, const ChainBody& body) {
  const std::string where = "link '" + body.link_name + "' (moved by joint '" + body.joint_name + "')";
  // Each link's <inertial> is checked as read; finite numbers can still overflow when merged.
  if (!body.inertia.allFinite()) fail(file, where + ": inertial parameters not finite after merging fixed links");
  if (body.inertia[0] == 0.0 && rotational(body.inertia).isZero(0.0)) {
    fail(file, where + ": no <inertial> (mass and inertia 0, with fixed links merged): a moving body needs one");
  }
}

/// M(q) must be positive definite for the dynamics and for adaptation to have a meaning: by
/// Cholesky at mid-range, the first joint whose pivot vanishes moves no mass or inertia of its own
/// (e.g. a massless last link, or a point mass on a last revolute axis).
void check_mass_matrix(const std::string& file, const SerialChain& chain, const KDL::Chain& kdl) {
  const int n = chain.dof();
  KDL::JntArray q(n);
  for (int i = 0; i < n; ++i) {
    const ChainBody& b = chain.bodies[i];
    q(i) = std::isfinite(b.lower) && std::isfinite(b.upper) ? 0.5 * (b.lower + b.upper) : 0.0;
  }
  KDL::JntSpaceInertiaMatrix mass(n);
  const Eigen::Vector3d& g = chain.gravity;
  KDL::ChainDynParam(kdl, KDL::Vector(g.x(), g.y(), g.z())).JntToMass(q, mass);
  Eigen::MatrixXd l = mass.data;
  const double scale = mass.data.norm();
  for (int k = 0; k < n; ++k) {
    const double pivot = l(k, k) - l.row(k).head(k).squaredNorm();
    if (!(pivot > 1e-12 * scale)) {
      fail(file, "joint '" + chain.bodies[k].joint_name +
                     "': moves no mass or inertia of its own (M(q) singular); give its links an <inertial>");
    }
    l(k, k) = std::sqrt(pivot);
    for (int i = k + 1; i < n; ++i) l(i, k) = (l(i, k) - l.row(i).head(k).dot(l.row(k).head(k))) / l(k, k);
  }
}

}  // namespace

UrdfChain load_urdf_chain(const std::string& file, const std::string& root, const std::string& tip,
                          const Eigen::Vector3d& gravity) {
  const std::string xml = read_urdf(file);
  if (nesting_depth(xml, kMaxUrdfDepth) > kMaxUrdfDepth) {
    fail(file, "elements nested more than " + std::to_string(kMaxUrdfDepth) + " deep, the most a URDF may nest");
  }
  std::string errors;
  urdf::ModelInterfaceSharedPtr parsed;
  {
    UrdfdomLog urdfdom;  // until the parse returns
    parsed = urdf::parseURDF(xml);
    errors = urdfdom.errors();
  }
  const ParsedModel model(std::move(parsed));
  if (!model || !errors.empty()) {
    fail(file, "does not parse as URDF (urdfdom: " + (errors.empty() ? "no reason given" : errors) + ")");
  }
  if (model->links_.size() > kMaxUrdfLinks) {
    fail(file, std::to_string(model->links_.size()) + " <link> elements, more than the " +
                   std::to_string(kMaxUrdfLinks) + " a URDF may have");
  }
  if (model->joints_.size() > kMaxUrdfJoints) {
    fail(file, std::to_string(model->joints_.size()) + " <joint> elements, more than the " +
                   std::to_string(kMaxUrdfJoints) + " a URDF may have");
  }
  check_tree(*model, file);
  UrdfChain out;
  out.chain.gravity = gravity;
  // Fixed joints are merged: `pending` is the current link's frame in the current body's frame
  // (in the root frame before the first moving joint, whose links stay with the base).
  Pose pending;
  for (const urdf::JointConstSharedPtr& joint : path_to(*model, file, root, tip)) {
    const std::string where = "joint '" + joint->name + "'";
    check_origin(file, where, joint->parent_to_joint_origin_transform);
    const Pose joint_pose = pending.then(to_pose(joint->parent_to_joint_origin_transform));
    const urdf::Link& child = *model->getLink(joint->child_link_name);
    check_inertial(file, child);
    switch (joint->type) {
      case urdf::Joint::FIXED:
        pending = joint_pose;
        if (!out.chain.bodies.empty()) {
          out.chain.bodies.back().inertia += transformed(link_parameters(child), pending);
        }
        continue;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC:
        break;
      default:
        fail(file, where + ": type not supported on a serial chain (expected revolute, continuous, prismatic or fixed)");
    }
    ChainBody body;
    body.joint = joint->type == urdf::Joint::PRISMATIC ? ChainBody::Joint::kPrismatic : ChainBody::Joint::kRevolute;
    body.joint_name = joint->name;
    body.link_name = child.name;
    body.rotation = joint_pose.rotation;
    body.origin = joint_pose.origin;
    const Vector3d axis(joint->axis.x, joint->axis.y, joint->axis.z);
    for (int k = 0; k < 3; ++k) expect_finite(file, where, std::string("axis ") + "xyz"[k], axis[k]);
    if (!(axis.norm() > 0.0)) fail(file, where + ": <axis> must not be zero");
    body.axis = axis.normalized();
    if (joint->type == urdf::Joint::CONTINUOUS) {
      body.lower = -std::numeric_limits<double>::infinity();
      body.upper = std::numeric_limits<double>::infinity();
    } else {
      if (!joint->limits) fail(file, where + ": <limit> needs lower < upper");
      expect_finite(file, where, "limit lower", joint->limits->lower);
      expect_finite(file, where, "limit upper", joint->limits->upper);
      if (!(joint->limits->lower < joint->limits->upper)) fail(file, where + ": <limit> needs lower < upper");
      body.lower = joint->limits->lower;
      body.upper = joint->limits->upper;
    }
    body.inertia = link_parameters(child);
    out.chain.bodies.push_back(std::move(body));
    pending = Pose{};
  }
  if (out.chain.bodies.empty()) fail(file, "no revolute or prismatic joint between '" + root + "' and '" + tip + "'");
  if (out.chain.dof() > kMaxDof) {
    fail(file, "chain '" + root + "' to '" + tip + "': expected at most " + std::to_string(kMaxDof) +
                   " moving joints, got " + std::to_string(out.chain.dof()));
  }
  for (const ChainBody& body : out.chain.bodies) check_body(file, body);
  out.chain.tip = pending.origin;

  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree) || !tree.getChain(root, tip, out.kdl)) {
    fail(file, "kdl_parser could not build the chain '" + root + "' to '" + tip + "'");
  }
  check_mass_matrix(file, out.chain, out.kdl);
  return out;
}

}  // namespace tasksync
