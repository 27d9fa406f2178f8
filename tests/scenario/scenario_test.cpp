// Scenario loading: the shipped scenarios, `extends`, `--set`, and every class of bad input
// giving a ConfigError that names the file, the field and what was expected.

#include "tasksync/scenario/scenario.hpp"

#include <gtest/gtest.h>

#include <set>
#include <sstream>

#include "runtime/run_helpers.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/plant_spec.hpp"

namespace tasksync {
namespace {

using test::scenario_path;

/// Loading must fail with a ConfigError whose message contains every fragment.
void expect_config_error(const std::string& file, const std::vector<std::string>& overrides,
                         const std::vector<std::string>& fragments) {
  try {
    load_scenario(file, overrides);
    ADD_FAILURE() << "no error for " << file;
  } catch (const ConfigError& e) {
    for (const std::string& f : fragments) {
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << "'" << f << "' not in: " << e.what();
    }
  }
}

TEST(Scenario, ShippedPaperScenariosLoad) {
  for (const char* name : {"paper-sim-nosync", "paper-sim-sync", "paper-sim-delay17",
                           "paper-sim-delay25", "paper-sim-nosubtask"}) {
    const Scenario s = load_scenario(scenario_path(std::string(name) + ".yaml"));
    EXPECT_EQ(s.name, name);
    ASSERT_EQ(s.agents.size(), 4u);
    EXPECT_EQ(s.links.size(), 8u);
    EXPECT_EQ(s.steps(), 20000);
    EXPECT_EQ(s.agents[0].q0.size(), 3);
    EXPECT_EQ(s.agents[1].q0.size(), 2);
    EXPECT_DOUBLE_EQ(s.agents[2].q0[0], -0.8);
    EXPECT_EQ(s.agents[3].theta_hat0.size(), 9);
  }
}

TEST(Scenario, ExtendsMergesAgentsById) {
  const Scenario s = load_scenario(scenario_path("paper-sim-nosubtask.yaml"));
  ASSERT_EQ(s.agents[0].gains.subtasks.size(), 1u);  // {type: none}: one term that adds nothing
  EXPECT_EQ(s.agents[0].gains.subtasks[0].kind, Subtask::Kind::kNone);
  ASSERT_EQ(s.agents[3].gains.subtasks.size(), 1u);
  EXPECT_EQ(s.agents[3].gains.subtasks[0].kind, Subtask::Kind::kNone);
  EXPECT_DOUBLE_EQ(s.agents[0].q0[1], 1.2);  // the rest of agent 1 comes from the base
  const Scenario base = load_scenario(scenario_path("paper-sim-sync.yaml"));
  ASSERT_EQ(base.agents[0].gains.subtasks.size(), 1u);  // the map form: one term
  EXPECT_EQ(base.agents[0].gains.subtasks[0].kind, Subtask::Kind::kJointCentering);
  EXPECT_EQ(base.agents[0].gains.subtasks[0].joints, std::vector<int>{0});  // 1-based in YAML
  ASSERT_EQ(base.agents[3].gains.subtasks.size(), 1u);
  EXPECT_EQ(base.agents[3].gains.subtasks[0].kind, Subtask::Kind::kManipulability);
}

TEST(Scenario, DelayScenarioCarriesThePapersDelays) {
  const Scenario s = load_scenario(scenario_path("paper-sim-delay25.yaml"));
  EXPECT_EQ(s.law, SyncLaw::kDelayCompensated);
  EXPECT_NEAR(s.links[0].delay().at(M_PI), 1.1, 1e-12);  // T12(pi) = 0.6 + 0.5 sin(pi/2)
  EXPECT_NEAR(s.links[5].delay().at(M_PI), 0.5, 1e-12);  // T43
  EXPECT_DOUBLE_EQ(s.links[0].d, 0.5);
  EXPECT_DOUBLE_EQ(s.agents[0].theta_hat0[0],
                   0.8 * true_parameters(s.agents[0].plant)[0]);
}

TEST(Scenario, OverridesApplyBeforeValidation) {
  const Scenario s = load_scenario(scenario_path("paper-sim-sync.yaml"),
                                   {"sync.Ks=2.5", "duration=1", "agents.1.q0=[0.4, 0.9]"});
  EXPECT_DOUBLE_EQ(s.ks, 2.5);
  EXPECT_EQ(s.steps(), 1000);
  EXPECT_DOUBLE_EQ(s.agents[1].q0[0], 0.4);
}

TEST(Scenario, NullMeansAbsentAndAgentKeysWinOverShared) {
  const Scenario s = load_scenario(scenario_path("paper-sim-sync.yaml"),
                                   {"agents.0.subtask=~", "agents.1.controller={theta_hat0: [1, 2, 3, 4, 5]}"});
  EXPECT_TRUE(s.agents[0].gains.subtasks.empty());
  EXPECT_DOUBLE_EQ(s.agents[1].theta_hat0[4], 5.0);  // its own list, though the shared scale is set
}

TEST(Scenario, RejectsOverridesThroughScalars) {
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"controller.Kt.0=1"}, {"--set controller.Kt.0"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"agents.9.q0=[1]"}, {"out of range"});
}

TEST(Scenario, RejectsUnbalancedGraph) {
  expect_config_error(scenario_path("paper-sim-sync.yaml"),
                      {"links=[{from: 1, to: 2}, {from: 2, to: 3}, {from: 3, to: 4}, {from: 4, to: 1}, "
                       "{from: 1, to: 3}]"},
                      {"paper-sim-sync.yaml", "links", "not balanced", "agent 1"});
}

TEST(Scenario, RejectsGraphThatIsNotStronglyConnected) {
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"links=[{between: [1, 2]}, {between: [3, 4]}]"},
                      {"links", "not strongly connected"});
}

TEST(Scenario, RejectsGainViolatingEq24) {
  expect_config_error(scenario_path("paper-sim-delay25.yaml"), {"sync.d=0.9"},
                      {"link 1->2", "eq. 24", "d = 0.9"});
}

TEST(Scenario, RejectsWrongSizes) {
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"agents.0.q0=[0.1, 0.2]"},
                      {"agents[0].q0", "expected 3 numbers", "got 2"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"controller.Kt=[1, 2]"},
                      {"controller.Kt", "expected 3 numbers"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"trajectory.amplitude=[1, 2, 3]"},
                      {"trajectory.amplitude", "expected 2 numbers"});
}

TEST(Scenario, RejectsUnknownKeysAndBadValues) {
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"sync.Kss=3"}, {"sync.Kss", "unknown key"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"sync.law=eq99"}, {"sync.law", "eq99"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"dt=-1"}, {"dt", "positive"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"agents.0.plant.links.1.mass=abc"},
                      {"agents[0].plant.links[1].mass", "number"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"agents.2.id=2"}, {"agents[2].id", "used twice"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"agents.1.q0=[0, 0]"}, {"agents[1].q0", "singular"});
  expect_config_error(scenario_path("paper-sim-delay17.yaml"),
                      {"links.0.delay={offset: 0.1, terms: [{amplitude: 0.5, omega: 1}]}"},
                      {"links[0].delay", "negative"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"nokey"}, {"--set nokey", "key.path=value"});
}

TEST(Scenario, RejectsMissingFieldsAndMalformedFiles) {
  const test::TempDir dir;
  expect_config_error(dir.write("missing.yaml", "name: x\ndt: 0.001\n"), {}, {"missing.yaml", "'duration'"});
  expect_config_error(dir.write("broken.yaml", "name: [unclosed\n"), {}, {"broken.yaml:", "malformed YAML"});
  expect_config_error((dir.path() / "absent.yaml").string(), {}, {"absent.yaml", "cannot read"});
}

TEST(Scenario, WarnsWhenDelayRateReachesOne) {
  const Scenario s = load_scenario(scenario_path("paper-sim-delay17.yaml"),
                                   {"links.0.delay={offset: 2.0, terms: [{amplitude: 0.6, omega: 2.0}]}"});
  ASSERT_EQ(s.warnings.size(), 2u);  // both directions of the pair
  EXPECT_NE(s.warnings[0].find("eq. 22"), std::string::npos);
}

TEST(Scenario, OmniExperimentLoadsWithItsDeviceEffects) {
  for (const char* name : {"omni-experiment-delay17", "omni-experiment-delay25", "omni-experiment-delay25-undirected"}) {
    SCOPED_TRACE(name);
    const Scenario s = load_scenario(scenario_path(std::string(name) + ".yaml"));
    ASSERT_EQ(s.agents.size(), 3u);
    EXPECT_EQ(s.trajectory.dim(), 3);
    for (const AgentSpec& a : s.agents) {
      EXPECT_EQ(a.plant.type, PlantSpec::Type::kPhantomOmni);
      EXPECT_EQ(a.theta_hat0.size(), 8);
      EXPECT_EQ(a.gains.gamma_inv.size(), 8);
      EXPECT_EQ(a.plant.device.torque_limit, VecQ::Constant(3, 0.44));  // the YAML anchor reaches all three
      EXPECT_EQ(a.plant.device.velocity_cutoff_hz, 50.0);
    }
  }
  EXPECT_EQ(load_scenario(scenario_path("omni-experiment-delay25.yaml")).links.size(), 3u);  // directed cycle
  EXPECT_EQ(load_scenario(scenario_path("omni-experiment-delay25-undirected.yaml")).links.size(), 6u);
}

TEST(Scenario, RejectsAMixOfTaskSpaces) {
  // A planar arm (2-D task) among Omnis (3-D): named, with both dimensions.
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"),
                      {"agents.2.plant={type: planar_arm, links: [{length: 1, mass: 1, inertia: 0.1}, "
                       "{length: 1, mass: 1, inertia: 0.1}]}",
                       "agents.2.q0=[0.5, 0.5]"},
                      {"agents[2]", "one task space", "agent 1 (phantom_omni) moves in 3-D",
                       "agent 3 (planar_arm) in 2-D"});
  // Omnis with a planar path.
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"),
                      {"trajectory={offset: [0, 0.15], amplitude: [0.06, 0.04], omega: [1, 1]}"},
                      {"trajectory.offset", "expected 3 axes", "phantom_omni moves in 3-D", "got 2"});
}

TEST(Scenario, RejectsPlanarPathsOutsideTheArmsReach) {
  // Agent 2 reaches 1.5 + 1.4 = 2.9 m; agent 3 (1.5, 0.6) nothing closer than 1.5 - 0.6 = 0.9 m.
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"trajectory.offset=[6.0, 6.0]"},
                      {"trajectory", "agent 1's workspace", "out of reach of the planar_arm"});
  expect_config_error(scenario_path("paper-sim-sync.yaml"), {"trajectory.offset=[0.5, 0.5]", "trajectory.amplitude=[0, 0]"},
                      {"trajectory", "agent 3's workspace"});
  EXPECT_NO_THROW(load_scenario(scenario_path("paper-sim-sync.yaml"), {"trajectory.offset=[0.7, 0.7]", "trajectory.amplitude=[0, 0]"}));
}

TEST(Scenario, RejectsOmniStatesAndPathsOutsideTheWorkspace) {
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"agents.0.q0=[0.1, 2.6, 0.1]"},
                      {"agents[0].q0", "joint ranges"});
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"trajectory.offset=[0, 0.25, 0.08]"},
                      {"trajectory", "workspace", "agent 1", "out of reach"});
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"agents.0.plant.links=[]"},
                      {"agents[0].plant.links", "phantom_omni"});
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"agents.0.plant.device.torque_limit=0"},
                      {"agents[0].plant.device.torque_limit", "> 0"});
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"agents.1.plant.type=omni"},
                      {"agents[1].plant.type", "planar_arm, phantom_omni or urdf"});
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"controller.gamma_inv=[1, 2, 3, 4, 5, 6, 7]"},
                      {"controller.gamma_inv", "expected 8 numbers"});
}


// dt K_t / M_jj(q0) >= 2 on a joint makes its damping unstable under the zero-order hold: the
// PUMA's last joint (M_66 = 4e-5 kg m^2) with K_t = 5 gives 125 at dt = 1 ms. Just below the
// limit loads.
TEST(Scenario, GainBeyondTheHoldLimitNamesTheJoint) {
  const std::string file = scenario_path("urdf-fleet-delay25.yaml");
  expect_config_error(file, {"agents.0.controller.Kt=[25, 25, 10, 0.02, 0.02, 5]"},
                      {file, "agents[0].controller.Kt", "joint 6: dt K_t / M_jj(q0) = 125", "expected K_t < 2 M_jj(q0) / dt = 0.08"});
  const Scenario s = load_scenario(file);
  const double limit = 2.0 * make_model(s.agents[0].plant)->mass_matrix(s.agents[0].q0)(5, 5) / s.dt;
  std::ostringstream kt;
  kt << "agents.0.controller.Kt=[25, 25, 10, 0.02, 0.02, " << 0.999 * limit << "]";
  EXPECT_NO_THROW(load_scenario(file, {kt.str()}));
  kt.str("");
  kt << "agents.0.controller.Kt=[25, 25, 10, 0.02, 0.02, " << 1.001 * limit << "]";
  expect_config_error(file, {kt.str()}, {"joint 6", ">= 2"});
}

TEST(Scenario, UrdfPlanarLumpedStartsFromThePaperTheta) {
  // Theta_hat(0) = 0.8 P Theta_std from the URDFs equals paper-sim's 0.8 Theta_lumped from Table I.
  const Scenario urdf = load_scenario(scenario_path("urdf-table1-lumped-delay25.yaml"));
  const Scenario planar = load_scenario(scenario_path("paper-sim-delay25.yaml"));
  ASSERT_EQ(urdf.agents.size(), planar.agents.size());
  for (size_t i = 0; i < urdf.agents.size(); ++i) {
    const VecP& expected = planar.agents[i].theta_hat0;
    ASSERT_EQ(urdf.agents[i].theta_hat0.size(), expected.size());
    EXPECT_LE((urdf.agents[i].theta_hat0 - expected).lpNorm<Eigen::Infinity>(), 1e-14 * expected.lpNorm<Eigen::Infinity>());
    EXPECT_EQ(urdf.agents[i].gains.gamma_inv, planar.agents[i].gains.gamma_inv);
  }
}

TEST(Scenario, RejectsPlanarLumpedOnAnArmThatIsNotPlanar) {
  const std::string file = scenario_path("urdf-table1-lumped-delay25.yaml");
  // The Panda's first body has its centre of mass off the link's x axis: named with the URDF and the joint.
  expect_config_error(file, {"agents.0.plant.file=../robots/panda.urdf"},
                      {file, "agents[0].plant.regressor", "panda.urdf", "joint 'joint1'", "m c_y = 0"});
  expect_config_error(file, {"agents.1.plant.task=position"}, {file, "agents[1].plant.regressor", "task: planar"});
  expect_config_error(file, {"agents.1.plant.gravity=[0, 0, -9.81]"}, {file, "agents[1].plant.gravity", "[0, -g, 0]"});
  expect_config_error(file, {"agents.1.plant.regressor=lumped"},
                      {"agents[1].plant.regressor", "expected serial_chain or planar_lumped, got 'lumped'"});
  expect_config_error(scenario_path("paper-sim-delay25.yaml"), {"agents.0.plant.regressor=planar_lumped"},
                      {"agents[0].plant.regressor", "only for a urdf plant"});
}


// ---- fleets and topologies (docs/scenarios.md, "Fleets and topologies") ----

/// The scenario's links as (from id, to id), in order.
std::vector<std::pair<int, int>> link_ids(const Scenario& s) {
  std::vector<std::pair<int, int>> out;
  for (const LinkSpec& l : s.links) out.emplace_back(s.agents[l.from].id, s.agents[l.to].id);
  return out;
}

/// Every directed link (a, b) together with (b, a), for each undirected pair in order.
std::vector<std::pair<int, int>> both_ways(const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::pair<int, int>> out;
  for (const auto& [a, b] : pairs) {
    out.emplace_back(a, b);
    out.emplace_back(b, a);
  }
  return out;
}

void expect_same_arm(const AgentSpec& a, const AgentSpec& b) {
  ASSERT_EQ(a.plant.links.size(), b.plant.links.size());
  for (size_t k = 0; k < a.plant.links.size(); ++k) {
    EXPECT_EQ(a.plant.links[k].length, b.plant.links[k].length);
    EXPECT_EQ(a.plant.links[k].mass, b.plant.links[k].mass);
    EXPECT_EQ(a.plant.links[k].inertia, b.plant.links[k].inertia);
  }
  EXPECT_EQ(a.q0, b.q0);
  EXPECT_EQ(a.theta_hat0, b.theta_hat0);
  ASSERT_EQ(a.gains.subtasks.size(), b.gains.subtasks.size());
  for (size_t k = 0; k < a.gains.subtasks.size(); ++k) EXPECT_EQ(a.gains.subtasks[k].kind, b.gains.subtasks[k].kind);
}

TEST(Fleet, UnperturbedMembersCycleThroughTheTemplates) {
  const Scenario ring = load_scenario(scenario_path("fleet-ring-16.yaml"));
  const Scenario table1 = load_scenario(scenario_path("paper-sim-delay25.yaml"));  // the same four arms by hand
  ASSERT_EQ(ring.agents.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(ring.agents[i].id, i + 1);
    expect_same_arm(ring.agents[i], table1.agents[i % 4]);
  }
  std::vector<std::pair<int, int>> pairs;
  for (int i = 1; i <= 16; ++i) pairs.emplace_back(i, i % 16 + 1);
  EXPECT_EQ(link_ids(ring), both_ways(pairs));
}

TEST(Fleet, PerturbationsStayInTheirBoundsAndAreReproducible) {
  const std::string file = scenario_path("fleet-128.yaml");
  const Scenario s = load_scenario(file);
  const Scenario templates = load_scenario(scenario_path("paper-sim-delay25.yaml"));
  ASSERT_EQ(s.agents.size(), 128u);
  double lowest = 2.0, highest = 0.0, sum = 0.0;
  int count = 0;
  for (const AgentSpec& a : s.agents) {
    const AgentSpec& t = templates.agents[(a.id - 1) % 4];
    ASSERT_EQ(a.plant.links.size(), t.plant.links.size());
    for (size_t k = 0; k < a.plant.links.size(); ++k) {
      const double mass = a.plant.links[k].mass / t.plant.links[k].mass;
      const double inertia = a.plant.links[k].inertia / t.plant.links[k].inertia;
      const double length = a.plant.links[k].length / t.plant.links[k].length;
      for (double f : {mass, inertia}) {
        EXPECT_GE(f, 0.9 - 1e-12);
        EXPECT_LE(f, 1.1 + 1e-12);
        lowest = std::min(lowest, f);
        highest = std::max(highest, f);
        sum += f;
        ++count;
      }
      EXPECT_NEAR(length, 1.0, 0.02 + 1e-12);
    }
    EXPECT_LE((a.q0 - t.q0).cwiseAbs().maxCoeff(), 0.05 + 1e-12);
    // Theta_hat(0) = 0.8 Theta_true of the member's own, perturbed arm (theta_hat0_scale).
    EXPECT_TRUE(a.theta_hat0.isApprox(0.8 * true_parameters(a.plant), 1e-12));
  }
  // Uniform over [0.9, 1.1]: the draws fill the range, with mean 1.
  EXPECT_LT(lowest, 0.91);
  EXPECT_GT(highest, 1.09);
  EXPECT_NEAR(sum / count, 1.0, 0.01);

  const Scenario again = load_scenario(file);
  for (size_t i = 0; i < s.agents.size(); ++i) expect_same_arm(s.agents[i], again.agents[i]);
  // Each member draws from its own stream: fewer members leave the others as they were.
  const Scenario half = load_scenario(file, {"fleet.count=64"});
  ASSERT_EQ(half.agents.size(), 64u);
  for (size_t i = 0; i < half.agents.size(); ++i) expect_same_arm(s.agents[i], half.agents[i]);
  const Scenario reseeded = load_scenario(file, {"fleet.seed=5"});
  EXPECT_NE(reseeded.agents[0].plant.links[0].mass, s.agents[0].plant.links[0].mass);
}

TEST(Fleet, HandWrittenAgentsOverrideMembersByIdAndMayAddMore) {
  const test::TempDir dir;
  const std::string file = dir.write("over.yaml", "extends: " + scenario_path("fleet-ring-16.yaml") +
                                                      "\n"
                                                      "agents:\n"
                                                      "  - {id: 3, q0: [-0.7, 1.7]}\n"
                                                      "  - id: 17\n"
                                                      "    plant: {type: planar_arm, links: [{length: 1.5, mass: 1, inertia: 0.1},"
                                                      " {length: 1.4, mass: 1, inertia: 0.1}]}\n"
                                                      "    q0: [0.5, 0.8]\n");
  const Scenario s = load_scenario(file);
  const Scenario plain = load_scenario(scenario_path("fleet-ring-16.yaml"));
  ASSERT_EQ(s.agents.size(), 17u);
  EXPECT_DOUBLE_EQ(s.agents[2].q0[0], -0.7);  // merged over member 3: its arm is kept
  EXPECT_EQ(s.agents[2].plant.links[1].length, plain.agents[2].plant.links[1].length);
  EXPECT_EQ(s.agents[16].id, 17);
  EXPECT_EQ(s.links.size(), 34u);  // the ring spans all 17 agents
  EXPECT_EQ(link_ids(s).back(), (std::pair{1, 17}));
}

TEST(Topology, EveryTypeGivesItsLinks) {
  const std::string file = scenario_path("fleet-ring-16.yaml");
  const std::string spread_off = "topology.link_defaults={delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}}";
  auto load = [&](std::vector<std::string> overrides) {
    overrides.push_back(spread_off);
    return load_scenario(file, overrides);
  };
  std::vector<std::pair<int, int>> expected;
  for (int i = 1; i <= 16; ++i) expected.emplace_back(i, i % 16 + 1);
  EXPECT_EQ(link_ids(load({"topology.type=directed_ring"})), expected);

  expected.clear();
  for (int a = 1; a <= 6; ++a) {
    for (int b = a + 1; b <= 6; ++b) expected.emplace_back(a, b);
  }
  EXPECT_EQ(link_ids(load({"topology.type=complete", "fleet.count=6"})), both_ways(expected));

  expected.clear();
  for (int i = 0; i < 16; ++i) {
    expected.emplace_back(i + 1, (i + 1) % 16 + 1);
    expected.emplace_back(i + 1, (i + 5) % 16 + 1);
  }
  EXPECT_EQ(link_ids(load({"topology.type=circulant", "topology.offsets=[1, 5]"})), expected);

  expected.clear();
  for (int leaf = 1; leaf <= 10; ++leaf) {
    if (leaf != 4) expected.emplace_back(4, leaf);
  }
  EXPECT_EQ(link_ids(load({"topology.type=star", "fleet.count=10", "topology.center=4"})), both_ways(expected));

  // A 4 x 4 torus: every agent joined both ways to the four around it, with wrap-around.
  const Scenario torus = load({"topology.type=torus", "topology.rows=4", "topology.cols=4"});
  const std::vector<std::pair<int, int>> torus_links = link_ids(torus);
  const std::set<std::pair<int, int>> got(torus_links.begin(), torus_links.end());
  std::set<std::pair<int, int>> grid;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      for (const auto& [dr, dc] : {std::pair{0, 1}, std::pair{0, 3}, std::pair{1, 0}, std::pair{3, 0}}) {
        grid.insert({r * 4 + c + 1, ((r + dr) % 4) * 4 + (c + dc) % 4 + 1});
      }
    }
  }
  EXPECT_EQ(got, grid);
  EXPECT_EQ(torus.links.size(), 64u);
}

TEST(Topology, RandomBalancedIsAUnionOfDisjointHamiltonianCycles) {
  const std::string file = scenario_path("fleet-128.yaml");
  for (int degree : {1, 2, 4}) {
    const Scenario s = load_scenario(file, {"topology.degree=" + std::to_string(degree), "fleet.count=24"});
    ASSERT_EQ(s.links.size(), static_cast<size_t>(24 * degree));
    const std::vector<std::pair<int, int>> links = link_ids(s);
    EXPECT_EQ(std::set(links.begin(), links.end()).size(), links.size());  // no link twice
    // Each block of 24 links is one cycle through every agent once.
    for (int c = 0; c < degree; ++c) {
      std::set<int> visited;
      int at = links[c * 24].first;
      for (int t = 0; t < 24; ++t) {
        const auto& [from, to] = links[c * 24 + t];
        EXPECT_EQ(from, at);
        visited.insert(from);
        at = to;
      }
      EXPECT_EQ(at, links[c * 24].first);
      EXPECT_EQ(visited.size(), 24u);
    }
    const CommunicationGraph g = s.graph();
    EXPECT_TRUE(g.balanced());
    EXPECT_TRUE(g.strongly_connected());
    EXPECT_EQ(link_ids(load_scenario(file, {"topology.degree=" + std::to_string(degree), "fleet.count=24"})), links);
  }
  EXPECT_NE(link_ids(load_scenario(file, {"topology.seed=9"})), link_ids(load_scenario(file)));
}

TEST(Topology, SpreadDrawsPaperShapedDelays) {
  const Scenario s = load_scenario(scenario_path("fleet-128.yaml"));
  double lowest = 1.0, highest = 0.0;
  for (const LinkSpec& l : s.links) {
    const double offset = l.delay().mean();
    EXPECT_GE(offset, 0.3);
    EXPECT_LE(offset, 0.6);
    lowest = std::min(lowest, offset);
    highest = std::max(highest, offset);
    EXPECT_NEAR(l.delay().lower_bound(), 0.1, 1e-12);            // amplitude = offset - 0.1
    EXPECT_NEAR(l.delay().upper_bound(), 2.0 * offset - 0.1, 1e-12);
    EXPECT_NEAR(l.delay().rate_bound(), 0.5 * (offset - 0.1), 1e-12);  // omega = 0.5
  }
  EXPECT_LT(lowest, 0.31);
  EXPECT_GT(highest, 0.59);
  // On an undirected topology both directions of a pair share one draw.
  const Scenario ring = load_scenario(scenario_path("fleet-ring-16.yaml"));
  for (size_t k = 0; k < ring.links.size(); k += 2) EXPECT_EQ(ring.links[k].delay().mean(), ring.links[k + 1].delay().mean());
  EXPECT_NE(ring.links[0].delay().mean(), ring.links[2].delay().mean());
}

TEST(Topology, HandWrittenLinksAddToTheTopology) {
  const std::string file = scenario_path("fleet-ring-16.yaml");
  const Scenario s = load_scenario(file, {"links=[{between: [1, 9]}]"});
  ASSERT_EQ(s.links.size(), 34u);
  EXPECT_EQ(link_ids(s)[32], (std::pair{1, 9}));
  EXPECT_EQ(s.links[32].delay().mean(), 0.0);  // link_defaults are for generated links only
  expect_config_error(file, {"links=[{between: [2, 1]}]"}, {"links[0]", "link 2->1 is listed twice"});
}

TEST(Fleet, RejectsBadFleetsAndTopologies) {
  const std::string file = scenario_path("fleet-128.yaml");
  expect_config_error(file, {"fleet.count=0"}, {"fleet.count", "expected 1 to 1024 agents, got 0"});
  expect_config_error(file, {"fleet.count=1025"}, {"fleet.count", "expected 1 to 1024"});
  expect_config_error(file, {"fleet.counts=3"}, {"fleet.counts: unknown key"});
  expect_config_error(file, {"fleet.templates.0.id=1"}, {"fleet.templates[0].id: unknown key"});
  expect_config_error(file, {"fleet.perturb.mass=1.5"}, {"fleet.perturb.mass", "[0, 1)"});
  // Table I's agent 3 reaches 2.1 m; the path goes out to 2.0 m.
  expect_config_error(file, {"fleet.perturb.length=0.1"},
                      {"fleet.templates[2]", "this template perturbed by fleet.perturb", "out of reach"});
  expect_config_error(file, {"topology.type=hypercube"}, {"topology.type", "expected ring, directed_ring", "'hypercube'"});
  expect_config_error(file, {"topology.type=circulant", "fleet.count=16", "topology.offsets=[2, 6]"},
                      {"topology.offsets", "not strongly connected", "gcd(offsets, 16) = 2"});
  expect_config_error(file, {"topology.type=circulant", "fleet.count=16", "topology.offsets=[1, 17]"},
                      {"topology.offsets[1]", "repeats"});
  expect_config_error(file, {"topology.type=torus", "fleet.count=16", "topology.rows=3", "topology.cols=5"},
                      {"topology.rows", "rows * cols = the agent count 16", "3 * 5 = 15"});
  expect_config_error(file, {"topology.type=complete", "fleet.count=18"},
                      {"topology", "agent", "more than 16 links", "kMaxIncomingLinks"});
  expect_config_error(file, {"topology.type=star", "fleet.count=18"}, {"topology", "more than 16 links"});
  expect_config_error(file, {"topology.degree=24", "fleet.count=24"}, {"topology.degree", "from 1 to 23"});
  expect_config_error(file, {"topology.link_defaults.spread.min_delay=0.4"},
                      {"topology.link_defaults.spread.min_delay", "the lowest offset"});
  expect_config_error(file, {"topology.link_defaults.d=0.9"}, {"topology.link_defaults", "violates eq. 24"});
  expect_config_error(file, {"topology.link_defaults.between=[1, 2]"}, {"topology.link_defaults.between: unknown key"});
  expect_config_error(file, {"topology.link_defaults.spread.offset=[0.6, 0.3]"},
                      {"topology.link_defaults.spread.offset", "lowest <= highest"});
}

}  // namespace
}  // namespace tasksync
