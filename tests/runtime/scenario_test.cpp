// Scenario loading: the shipped scenarios, `extends`, `--set`, and every class of bad input
// giving a ConfigError that names the file, the field and what was expected.

#include "tasksync/runtime/scenario.hpp"

#include <gtest/gtest.h>

#include "run_helpers.hpp"
#include "tasksync/runtime/config_node.hpp"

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
  EXPECT_EQ(s.agents[0].gains.subtask.kind, Subtask::Kind::kNone);
  EXPECT_EQ(s.agents[3].gains.subtask.kind, Subtask::Kind::kNone);
  EXPECT_DOUBLE_EQ(s.agents[0].q0[1], 1.2);  // the rest of agent 1 comes from the base
  const Scenario base = load_scenario(scenario_path("paper-sim-sync.yaml"));
  EXPECT_EQ(base.agents[0].gains.subtask.kind, Subtask::Kind::kJointCentering);
  EXPECT_EQ(base.agents[0].gains.subtask.joints, std::vector<int>{0});  // 1-based in YAML
  EXPECT_EQ(base.agents[3].gains.subtask.kind, Subtask::Kind::kManipulability);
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
  EXPECT_EQ(s.agents[0].gains.subtask.kind, Subtask::Kind::kNone);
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
                      {"agents[1].plant.type", "planar_arm or phantom_omni"});
  expect_config_error(scenario_path("omni-experiment-delay25.yaml"), {"controller.gamma_inv=[1, 2, 3, 4, 5, 6, 7]"},
                      {"controller.gamma_inv", "expected 8 numbers"});
}

}  // namespace
}  // namespace tasksync
