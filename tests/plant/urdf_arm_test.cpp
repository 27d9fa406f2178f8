// URDF arms: the loader's own chain against kdl_parser's, kinematics against KDL and finite
// differences, the Omni and Table I URDFs against the hand-derived models, and bad input (issue 27:
// loops, impossible inertials, urdfdom's own errors).

#include "tasksync/plant/urdf_arm.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <fstream>

#include "eigen_compare.hpp"
#include "tasksync/plant/kdl_reference.hpp"
#include "tasksync/plant/omni.hpp"
#include "tasksync/plant/planar_arm.hpp"
#include "urdf_files.hpp"

namespace tasksync {
namespace {

using test::matrices_near;

/// A state inside the joint ranges (angles within +-range where unbounded).
VecQ random_configuration(const UrdfArmModel& arm, test::RandomStates& random) {
  const JointLimits limits = arm.joint_limits();
  VecQ q(arm.dof());
  for (int i = 0; i < arm.dof(); ++i) {
    const double lo = std::max(limits.lower[i], -M_PI), hi = std::min(limits.upper[i], M_PI);
    q[i] = random.scalar(lo, hi);
  }
  return q;
}

TEST(UrdfArm, MixedChainKinematicsMatchKdl) {
  const UrdfChain loaded = test::load_mixed_chain();
  const UrdfArmModel arm(loaded, UrdfTask::kPosition);
  ASSERT_EQ(arm.dof(), 4);  // fixed joints merged, the off-chain camera ignored
  KdlReference kdl(loaded.kdl, KDL::Vector(0, 0, -9.81));
  test::RandomStates random(41);
  for (int k = 0; k < 50; ++k) {
    const VecQ q = random_configuration(arm, random);
    EXPECT_TRUE(matrices_near(arm.forward_kinematics(q), kdl.tip_position(q), 1e-12));
    EXPECT_TRUE(matrices_near(arm.jacobian(q), kdl.tip_jacobian(q), 1e-12));
  }
}

TEST(UrdfArm, ForwardDynamicsMatchKdl) {
  for (const UrdfChain& loaded : {test::load_mixed_chain(), test::load_robot("puma560.urdf", "base", "tool", {0, 0, -9.81}),
                                  test::load_robot("panda.urdf", "base", "tool", {0, 0, -9.81})}) {
    const UrdfArmModel arm(loaded, UrdfTask::kPosition);
    const Eigen::Vector3d& g = loaded.chain.gravity;
    KdlReference kdl(loaded.kdl, KDL::Vector(g.x(), g.y(), g.z()));
    test::RandomStates random(45);
    for (int k = 0; k < 50; ++k) {
      const VecQ q = random_configuration(arm, random), qdot = random.vector(arm.dof(), 2.0),
                 u = random.vector(arm.dof(), 5.0);
      const VecQ expected = kdl.mass_matrix(q).ldlt().solve(u - kdl.inverse_dynamics(q, qdot, VecQ::Zero(arm.dof())));
      EXPECT_TRUE(matrices_near(arm.forward_dynamics(q, qdot, u), expected, 1e-9 * expected.lpNorm<Eigen::Infinity>()));
    }
  }
}

TEST(UrdfArm, JacobianRateAndManipulabilityMatchFiniteDifferences) {
  for (UrdfTask task : {UrdfTask::kPosition, UrdfTask::kPlanar}) {
    const UrdfArmModel arm(test::load_mixed_chain(), task);
    test::RandomStates random(42);
    for (int k = 0; k < 20; ++k) {
      const VecQ q = random_configuration(arm, random);
      const VecQ qdot = random.vector(arm.dof(), 1.0);
      // Central differences with h = 1e-6: truncation ~ h^2 |d^3 f| and rounding ~ 1e-16 / h, both
      // below 1e-8 for these unit-sized quantities.
      constexpr double h = 1e-6;
      const MatXQ j_dot_fd = (arm.jacobian(q + h * qdot) - arm.jacobian(q - h * qdot)) / (2 * h);
      EXPECT_TRUE(matrices_near(arm.jacobian_derivative(q, qdot), j_dot_fd, 1e-8));
      VecX x_once;  // the controller's single pass equals the separate calls
      MatXQ j_once, j_dot_once;
      arm.task_kinematics(q, qdot, x_once, j_once, j_dot_once);
      EXPECT_TRUE(matrices_near(x_once, arm.forward_kinematics(q), 1e-15));
      EXPECT_TRUE(matrices_near(j_once, arm.jacobian(q), 1e-15));
      EXPECT_TRUE(matrices_near(j_dot_once, arm.jacobian_derivative(q, qdot), 1e-15));

      VecQ gradient, rate, g_plus, g_minus, unused;
      const double w = arm.manipulability(q, qdot, gradient, rate);
      const MatXQ j = arm.jacobian(q);
      EXPECT_NEAR(w, (j * j.transpose()).determinant(), 1e-12 * std::max(1.0, w));
      VecQ gradient_fd(arm.dof());
      for (int c = 0; c < arm.dof(); ++c) {
        const VecQ e = VecQ::Unit(arm.dof(), c);
        gradient_fd[c] = (arm.manipulability(q + h * e, qdot, unused, unused) -
                          arm.manipulability(q - h * e, qdot, unused, unused)) / (2 * h);
      }
      EXPECT_TRUE(matrices_near(gradient, gradient_fd, 1e-8));
      arm.manipulability(q + h * qdot, qdot, g_plus, unused);
      arm.manipulability(q - h * qdot, qdot, g_minus, unused);
      EXPECT_TRUE(matrices_near(rate, (g_plus - g_minus) / (2 * h), 1e-8));
    }
  }
}

TEST(UrdfArm, OmniUrdfMatchesTheHandDerivedOmni) {
  const OmniModel omni;
  const UrdfArmModel arm(test::load_robot("phantom-omni.urdf", "base", "gimbal", {0, -9.8, 0}), UrdfTask::kPosition);
  EXPECT_TRUE(matrices_near(arm.joint_limits().lower, omni.joint_limits().lower, 0.0));
  EXPECT_TRUE(matrices_near(arm.joint_limits().upper, omni.joint_limits().upper, 0.0));
  test::RandomStates random(43);
  for (int k = 0; k < 50; ++k) {
    const VecQ q = random_configuration(arm, random);
    const VecQ qdot = random.vector(3, 3.0);
    VecQ grad_a, rate_a, grad_b, rate_b;
    EXPECT_TRUE(matrices_near(arm.forward_kinematics(q), omni.forward_kinematics(q), 1e-14));
    EXPECT_TRUE(matrices_near(arm.jacobian(q), omni.jacobian(q), 1e-14));
    EXPECT_TRUE(matrices_near(arm.jacobian_derivative(q, qdot), omni.jacobian_derivative(q, qdot), 1e-13));
    const double w = omni.manipulability(q, qdot, grad_b, rate_b);
    EXPECT_NEAR(arm.manipulability(q, qdot, grad_a, rate_a), w, 1e-12 * w);
    EXPECT_TRUE(matrices_near(grad_a, grad_b, 1e-9 * grad_b.norm()));
    EXPECT_TRUE(matrices_near(rate_a, rate_b, 1e-9 * std::max(rate_b.norm(), 1e-9)));
    EXPECT_TRUE(matrices_near(arm.mass_matrix(q), omni.mass_matrix(q), 1e-15));
    EXPECT_TRUE(matrices_near(arm.bias_torque(q, qdot), omni.bias_torque(q, qdot), 1e-14));
  }
}

TEST(UrdfArm, TableOneUrdfsMatchThePlanarArms) {
  const std::vector<std::vector<PlanarLink>> table1 = test::table1_links();
  test::RandomStates random(44);
  for (size_t agent = 0; agent < table1.size(); ++agent) {
    const PlanarArmModel planar(table1[agent]);
    const UrdfArmModel arm(test::load_table1(static_cast<int>(agent) + 1), UrdfTask::kPlanar);
    ASSERT_EQ(arm.dof(), planar.dof());
    for (int k = 0; k < 20; ++k) {
      const VecQ q = random.vector(arm.dof(), M_PI), qdot = random.vector(arm.dof(), 3.0);
      VecQ grad_a, rate_a, grad_b, rate_b;
      EXPECT_TRUE(matrices_near(arm.forward_kinematics(q), planar.forward_kinematics(q), 1e-14));
      EXPECT_TRUE(matrices_near(arm.jacobian(q), planar.jacobian(q), 1e-14));
      EXPECT_TRUE(matrices_near(arm.jacobian_derivative(q, qdot), planar.jacobian_derivative(q, qdot), 1e-13));
      EXPECT_NEAR(arm.manipulability(q, qdot, grad_a, rate_a), planar.manipulability(q, qdot, grad_b, rate_b), 1e-12);
      EXPECT_TRUE(matrices_near(grad_a, grad_b, 1e-12));
      EXPECT_TRUE(matrices_near(rate_a, rate_b, 1e-11));
      EXPECT_TRUE(matrices_near(arm.mass_matrix(q), planar.mass_matrix(q), 1e-13));
      EXPECT_TRUE(matrices_near(arm.bias_torque(q, qdot), planar.bias_torque(q, qdot), 1e-12));
    }
  }
}

/// The message load_urdf_chain throws for `urdf` (written to a file), or "" if it loads.
std::string load_error(const std::string& urdf, const std::string& root = "base", const std::string& tip = "tool") {
  // A folder of this process's own: ctest runs the tests of this file in parallel processes, and
  // one shared file was overwritten between another's write and its read.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("tasksync-urdf-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "tasksync-bad.urdf").string();
  std::ofstream(file) << urdf;
  std::string error;
  try {
    load_urdf_chain(file, root, tip, {0, 0, -9.81});
  } catch (const std::invalid_argument& e) {
    error = e.what();
  }
  std::filesystem::remove_all(dir);
  return error;
}

/// A one-joint robot: base -> (joint of `type`) -> arm -> fixed -> tool, `arm` with `inertial`.
std::string one_joint(const std::string& type, const std::string& inertial) {
  return "<robot name='r'><link name='base'/><joint name='j1' type='" + type +
         "'><parent link='base'/><child link='arm'/><axis xyz='0 0 1'/>"
         "<limit lower='-1' upper='1' effort='1' velocity='1'/></joint><link name='arm'>" + inertial +
         "</link><joint name='tool_joint' type='fixed'><parent link='arm'/><child link='tool'/>"
         "<origin xyz='0.5 0 0'/></joint><link name='tool'/></robot>";
}

const std::string kGoodInertial =
    "<inertial><origin xyz='0.25 0 0'/><mass value='1'/><inertia ixx='0.01' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>";

TEST(UrdfChainErrors, NameTheFileAndTheElement) {
  EXPECT_EQ(load_error(one_joint("revolute", kGoodInertial)), "");
  EXPECT_NE(load_error("<robot name='r'><link name='base'>").find("does not parse as URDF"), std::string::npos);
  try {
    load_urdf_chain("/nonexistent/arm.urdf", "base", "tool", {0, 0, -9.81});
    ADD_FAILURE() << "a missing file loaded";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/arm.urdf: cannot read the file");
  }
  EXPECT_NE(load_error(one_joint("revolute", kGoodInertial), "base", "gripper").find("link 'gripper': no such <link>"),
            std::string::npos);
  EXPECT_NE(load_error(one_joint("revolute", kGoodInertial), "tool", "base").find("is not below link 'tool'"),
            std::string::npos);
  for (const std::string type : {"floating", "planar"}) {
    const std::string message = load_error(one_joint(type, kGoodInertial));
    EXPECT_NE(message.find("tasksync-bad.urdf: joint 'j1': type not supported"), std::string::npos) << message;
  }
  EXPECT_NE(load_error(one_joint("revolute", "")).find("link 'arm' (moved by joint 'j1'): no <inertial>"),
            std::string::npos);
  // A point mass on the only revolute axis: nothing for the joint to turn.
  const std::string on_axis =
      "<inertial><mass value='1'/><inertia ixx='0' ixy='0' ixz='0' iyy='0' iyz='0' izz='0'/></inertial>";
  EXPECT_NE(load_error(one_joint("revolute", on_axis)).find("joint 'j1': moves no mass or inertia"), std::string::npos);
  const std::string not_physical =
      "<inertial><mass value='1'/><inertia ixx='-0.1' ixy='0' ixz='0' iyy='0.01' iyz='0' izz='0.01'/></inertial>";
  EXPECT_NE(load_error(one_joint("revolute", not_physical)).find("not positive semi-definite"), std::string::npos);
}

/// The message load_urdf_chain throws for tests/plant/urdf/`name`, or "" if it loads.
std::string test_file_error(const std::string& name, const std::string& tip) {
  try {
    load_urdf_chain(std::string(TASKSYNC_TEST_URDF_DIR) + "/" + name, "base", tip, {0, 0, -9.81});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

// Issue 27: these spun at 100 % CPU for ever (a hang times the test out).
TEST(UrdfHostile, JointLoopsAreRefusedNamingTheLink) {
  EXPECT_NE(test_file_error("joint-loop.urdf", "tool")
                .find("joint-loop.urdf: link 'link1': child of two joints ('joint1' and 'joint3'): a URDF is a tree"),
            std::string::npos);
  EXPECT_NE(test_file_error("detached-loop.urdf", "b")
                .find("detached-loop.urdf: link 'a': on a joint loop ('a' -> 'b' -> 'a')"),
            std::string::npos);
  const std::string self_loop =
      "<robot name='r'><link name='base'/><link name='tool'/><joint name='j' type='fixed'><parent link='tool'/>"
      "<child link='tool'/></joint></robot>";
  EXPECT_NE(load_error(self_loop).find("link 'tool': on a joint loop ('tool' -> 'tool')"), std::string::npos);
}

std::string inertial(const std::string& mass, const std::string& ixx, const std::string& iyy, const std::string& izz,
                     const std::string& ixy = "0") {
  return "<inertial><mass value='" + mass + "'/><inertia ixx='" + ixx + "' ixy='" + ixy + "' ixz='0' iyy='" + iyy +
         "' iyz='0' izz='" + izz + "'/></inertial>";
}

TEST(UrdfHostile, ImpossibleInertialsAreRefusedNamingTheLink) {
  // Issue 27: urdfdom logged an error for izz="nan" and kept the link with zeros.
  const std::string nan = test_file_error("nan-inertia.urdf", "tool");
  EXPECT_NE(nan.find("does not parse as URDF (urdfdom: Inertial: inertia element izz is not a valid double; "
                     "Could not parse inertial element for Link [link3])"),
            std::string::npos)
      << nan;
  for (const std::string bad : {"nan", "inf", "-inf", "1e999"}) {
    EXPECT_NE(load_error(one_joint("revolute", inertial("1", "0.01", "0.01", bad))).find("izz"), std::string::npos)
        << bad;
    EXPECT_NE(load_error(one_joint("revolute", inertial(bad, "0.01", "0.01", "0.01"))).find("mass"), std::string::npos)
        << bad;
  }
  EXPECT_NE(load_error(one_joint("revolute", inertial("-1", "0.01", "0.01", "0.01")))
                .find("link 'arm': inertial: mass = -1: expected >= 0"),
            std::string::npos);
  // Diagonal entries all >= 0, but a product of inertia makes a moment negative.
  EXPECT_NE(load_error(one_joint("revolute", inertial("1", "0.01", "0.01", "0.01", "0.02")))
                .find("link 'arm': inertial: inertia is not positive semi-definite (principal moments -0.01, 0.01, 0.03)"),
            std::string::npos);
  EXPECT_NE(load_error(one_joint("revolute", inertial("1", "0.01", "0.01", "0.05")))
                .find("link 'arm': inertial: inertia breaks the triangle inequality (principal moments 0.01, 0.01, "
                      "0.05): no rigid body has it"),
            std::string::npos);
  // A thin rod (0, I, I) is the triangle inequality's edge; a massless link and a moment about one
  // axis only (Table I's planar links) are accepted as docs/robots.md says.
  for (const std::string& good : {inertial("1", "0", "0.01", "0.01"), inertial("0", "0", "0", "0.01"),
                                  inertial("1", "0", "0", "0.01"), inertial("1", "0.01", "0.01", "0.02")}) {
    EXPECT_EQ(load_error(one_joint("revolute", good)), "") << good;
  }
}

TEST(UrdfHostile, NonFiniteNumbersAreRefused) {
  const std::string good = one_joint("revolute", kGoodInertial);
  for (const auto& [from, to] : {std::pair{"<axis xyz='0 0 1'/>", "<axis xyz='0 nan 1'/>"},
                                 {"lower='-1'", "lower='-inf'"},
                                 {"upper='1'", "upper='nan'"},
                                 {"<origin xyz='0.5 0 0'/>", "<origin xyz='0.5 inf 0'/>"},
                                 {"<origin xyz='0.25 0 0'/>", "<origin xyz='0.25 0 0' rpy='0 nan 0'/>"}}) {
    std::string urdf = good;
    urdf.replace(urdf.find(from), std::string(from).size(), to);
    EXPECT_NE(load_error(urdf).find("does not parse as URDF (urdfdom: "), std::string::npos) << to;
  }
}

TEST(UrdfHostile, UrdfdomSpeaksInTheLogFormat) {
  // <parent> without its link: urdfdom informs, then fails to build the tree.
  testing::internal::CaptureStderr();
  const std::string message = load_error(
      "<robot name='r'><link name='base'/><link name='tool'/><joint name='j1' type='fixed'><parent/>"
      "<child link='tool'/></joint></robot>");
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(message.find("does not parse as URDF (urdfdom: Failed to build tree: Joint [j1] is missing a parent"),
            std::string::npos)
      << message;
  EXPECT_NE(err.find(" info: urdfdom: no parent link name specified for Joint link [j1]. this might be the root?\n"),
            std::string::npos)
      << err;
  EXPECT_EQ(err.find("Error"), std::string::npos) << err;  // none in console_bridge's own format
}

TEST(UrdfHostile, ShippedRobotsLoad) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(TASKSYNC_ROBOT_DIR)) {
    if (entry.path().extension() != ".urdf") continue;
    const std::string tip = entry.path().stem() == "phantom-omni" ? "gimbal" : "tool";
    EXPECT_NO_THROW(load_urdf_chain(entry.path().string(), "base", tip, {0, 0, -9.81})) << entry.path();
    ++count;
  }
  EXPECT_EQ(count, 7);
}

}  // namespace
}  // namespace tasksync
