// A table of bad inputs, one or more per block of the scenario file: each must be refused with a
// ConfigError that begins "FILE: FIELD: " (the file, then the field's full path) and says what was
// expected. Every range rule is reached through the loader here, wherever its owner keeps it
// (netem's LinkModel, netem::check of a jitter buffer, FailurePolicy::check, OperatorSpec::check,
// the scenario's own).

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "runtime/run_helpers.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {
namespace {

struct BadInput {
  const char* scenario;
  std::vector<std::string> set;
  const char* field;     ///< the full path the message must name, right after the file
  const char* expected;  ///< a fragment of what it says was expected
};

const BadInput kBadInputs[] = {
    // Top level and the scenario's own numbers.
    {"paper-sim-sync.yaml", {"colour=blue"}, "colour", "unknown key (expected one of: name, description"},
    {"paper-sim-sync.yaml", {"name=[a, b]"}, "name", "expected a text value"},
    {"paper-sim-sync.yaml", {"name=caf\xe9"}, "name", "expected UTF-8 text"},
    // The name is runs/<name>: nothing that leaves runs/, nothing empty, nothing huge.
    {"paper-sim-sync.yaml", {"name=../../tmp/x"}, "name", "expected 1 to 128 letters, digits, '-', '_' or '.', not beginning with '.' (it names runs/<name>)"},
    {"paper-sim-sync.yaml", {"name=a/b"}, "name", "expected 1 to 128 letters"},
    {"paper-sim-sync.yaml", {"name=''"}, "name", "expected 1 to 128 letters"},
    {"paper-sim-sync.yaml", {"name=.hidden"}, "name", "expected 1 to 128 letters"},
    {"paper-sim-sync.yaml", {"name=" + std::string(129, 'a')}, "name", "expected 1 to 128 letters"},
    {"paper-sim-sync.yaml", {"description=a\xff b"}, "description", "expected UTF-8 text"},
    {"paper-sim-sync.yaml", {"duration=-1"}, "duration", "expected a positive number, got -1"},
    {"paper-sim-sync.yaml", {"duration=abc"}, "duration", "expected a finite number, got 'abc'"},
    {"paper-sim-sync.yaml", {"dt=0"}, "dt", "expected a positive number"},
    {"paper-sim-sync.yaml", {"dt=0.0007"}, "duration", "whole number of control steps"},
    {"paper-sim-sync.yaml", {"duration=1e9"}, "duration", "expected at most 1000000000 control steps dt, got 1e+12"},
    {"paper-sim-delay25.yaml", {"links.0.delay={trace: /dev/zero}"}, "links[0].delay.trace", "cannot read the file: not a regular file"},
    {"paper-sim-sync.yaml", {"seed=-2"}, "seed", "expected an integer >= 0"},
    {"paper-sim-sync.yaml", {"seed=1.5"}, "seed", "expected an integer"},
    {"paper-sim-sync.yaml", {"integrator.substeps=0"}, "integrator.substeps", "expected an integer in [1, 1000] (kMaxSubsteps)"},
    {"paper-sim-sync.yaml", {"integrator.substeps=1000000000"}, "integrator.substeps", "expected an integer in [1, 1000]"},
    // Sizes: the history a link holds (the loader must not allocate it to find out).
    {"paper-sim-delay25.yaml", {"dt=1e-7", "duration=10"}, "links[0]",
     "link 1->2: its longest delay, with the jitter buffer's playout and window, spans"},
    {"paper-sim-sync.yaml", {"integrator.order=4"}, "integrator.order", "unknown key (expected one of: substeps)"},
    {"paper-sim-sync.yaml", {"output.sample_period=0.0001"}, "output.sample_period", "expected at least dt"},
    {"paper-sim-sync.yaml", {"output={}"}, "output", "missing required key 'sample_period'"},
    {"paper-sim-sync.yaml", {"wire.max_abs_value=0"}, "wire.max_abs_value", "expected a positive number"},
    {"paper-sim-sync.yaml", {"ros2.mirror=maybe"}, "ros2.mirror", "expected true or false"},
    {"paper-sim-sync.yaml", {"security.dir=/nonexistent"}, "security.dir", "expected a directory of DDS Security"},
    // Sync law.
    {"paper-sim-sync.yaml", {"sync.law=eq26"}, "sync.law", "expected none, eq17 or eq25, got 'eq26'"},
    {"paper-sim-sync.yaml", {"sync.Ks=-1"}, "sync.Ks", "expected Ks >= 0"},
    {"paper-sim-sync.yaml", {"sync.Ks=~"}, "sync", "missing required key 'Ks'"},
    {"paper-sim-sync.yaml", {"sync.d=0"}, "sync.d", "expected a positive number"},
    {"paper-sim-delay25.yaml", {"sync.d=0.9"}, "links[0]", "violates eq. 24"},
    // The failure policy, its defaults included.
    {"paper-sim-sync.yaml", {"failure.deadline=0.0001"}, "failure.deadline", "expected at least dt"},
    {"paper-sim-sync.yaml", {"failure.drop_after=0.01"}, "failure.drop_after", "expected drop_after > deadline"},
    {"paper-sim-sync.yaml", {"failure.fade=0"}, "failure.fade", "expected a positive number"},
    {"paper-sim-sync.yaml", {"failure.grace=1"}, "failure.grace", "unknown key (expected one of: deadline, fade"},
    {"paper-sim-sync.yaml", {"dt=0.1", "duration=1", "output.sample_period=0.1"}, "failure.deadline", "expected at least dt"},
    // Trajectory and controller.
    {"paper-sim-sync.yaml", {"trajectory.amplitude=[1, 2, 3]"}, "trajectory.amplitude", "expected 2 numbers"},
    {"paper-sim-sync.yaml", {"trajectory.speed=1"}, "trajectory.speed", "unknown key"},
    {"paper-sim-sync.yaml", {"controller.Kt=-1"}, "controller.Kt", "expected positive gains"},
    {"paper-sim-sync.yaml", {"controller.Ki=1"}, "controller.Ki", "unknown key"},
    {"paper-sim-sync.yaml", {"controller.gamma_inv={inertial: 0.002}"}, "controller.gamma_inv",
     "missing required key 'gravity'"},
    // Agents, plants, devices and sub-tasks.
    {"paper-sim-sync.yaml", {"agents.0.id=0"}, "agents[0].id", "expected a positive integer"},
    {"paper-sim-sync.yaml", {"agents.0.q0=[0.1, 0.2]"}, "agents[0].q0", "expected 3 numbers"},
    {"paper-sim-sync.yaml", {"agents.0.plant.colour=red"}, "agents[0].plant.colour", "unknown key"},
    {"paper-sim-sync.yaml", {"agents.0.plant.links.1.mass=0"}, "agents[0].plant.links[1].mass", "positive"},
    {"paper-sim-sync.yaml", {"agents.0.plant.device={torque_limit: 0}"}, "agents[0].plant.device.torque_limit",
     "expected torque limits > 0"},
    {"paper-sim-sync.yaml", {"agents.0.subtask={type: wobble, gain: 1}"}, "agents[0].subtask.type",
     "expected none, joint_centering, manipulability, joint_limits or obstacle_avoidance"},
    {"paper-sim-sync.yaml", {"agents.0.subtask=[{type: none}, 1]"}, "agents[0].subtask[1]", "expected a sub-task"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask=[{type: none}, {type: none}, {type: none}, {type: none}, {type: none}, {type: none},"
      " {type: none}, {type: none}, {type: none}]"},
     "agents[0].subtask", "expected at most 8 sub-tasks (kMaxSubtasks), got 9"},
    {"paper-sim-sync.yaml", {"agents.0.subtask=[{type: manipulability, gain: 0}]"}, "agents[0].subtask[0].gain",
     "expected a positive number"},
    {"paper-sim-sync.yaml", {"agents.0.subtask=[{type: joint_limits, gain: 1, upper: [1, 1, 1]}]"},
     "agents[0].subtask[0]", "missing required key 'lower'"},
    {"paper-sim-sync.yaml", {"agents.0.subtask=[{type: joint_limits, gain: 1, lower: [0, 0], upper: [1, 1, 1]}]"},
     "agents[0].subtask[0].lower", "expected 3 numbers"},
    {"paper-sim-sync.yaml", {"agents.0.subtask=[{type: joint_limits, gain: 1, lower: [0, 0, 0], upper: [1, 0, 1]}]"},
     "agents[0].subtask[0].upper[1]", "expected upper > lower for joint 2"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5, obstacles: []}"},
     "agents[0].subtask.obstacles", "expected at least one obstacle"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0, influence: 0.5,"
      " obstacles: [{shape: sphere, centre: [1, 1], radius: 0.1}]}"},
     "agents[0].subtask.clearance", "expected a clearance > 0"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.2, influence: 0.2,"
      " obstacles: [{shape: sphere, centre: [1, 1], radius: 0.1}]}"},
     "agents[0].subtask.influence", "expected an influence distance > the clearance"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5, link_points: 17,"
      " obstacles: [{shape: sphere, centre: [1, 1], radius: 0.1}]}"},
     "agents[0].subtask.link_points", "expected 0 to 16 points"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5,"
      " obstacles: [{shape: sphere, centre: [1, 1, 0], radius: 0.1}]}"},
     "agents[0].subtask.obstacles[0].centre", "expected 2 numbers, the task frame's axes"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5,"
      " obstacles: [{shape: sphere, centre: [1, 1], radius: -1}]}"},
     "agents[0].subtask.obstacles[0].radius", "expected a radius > 0"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5,"
      " obstacles: [{shape: plane, point: [1, 1], normal: [0, 0]}]}"},
     "agents[0].subtask.obstacles[0].normal", "expected a non-zero normal"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5,"
      " obstacles: [{shape: plane, point: [1, 1], normal: [0, 1], radius: 1}]}"},
     "agents[0].subtask.obstacles[0].radius", "only for a sphere"},
    {"paper-sim-sync.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5,"
      " obstacles: [{shape: cube, point: [1, 1]}]}"},
     "agents[0].subtask.obstacles[0].shape", "expected sphere or plane"},
    {"paper-sim-sync.yaml", {"agents.1.subtask={type: joint_limits, gain: 1, lower: [0, 0], upper: [1, 1]}"},
     "agents[1].subtask", "a sub-task needs a redundant arm"},
    {"urdf-fleet-delay25.yaml",
     {"agents.0.subtask={type: joint_limits, gain: 1, lower: [0, 0, 0, 0, 0, 0], upper: [1, 1, 1, 1, 1, 1]}"},
     "agents[0].subtask.lower", "only for a planar arm: a urdf"},
    {"urdf-fleet-delay25.yaml",
     {"agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5,"
      " obstacles: [{shape: sphere, centre: [1, 1], radius: 0.1}]}"},
     "agents[0].subtask.obstacles[0].centre", "expected 3 numbers, the task frame's axes"},
    {"paper-sim-sync.yaml", {"agents.0.subtask={type: joint_centering, gain: 2.0, joints: [9], targets: [0.2]}"},
     "agents[0].subtask.joints[0]", "expected a joint number from 1 to 3"},
    // A link's impairments: every range rule of netem's LinkModel, at its own field.
    {"paper-sim-delay17.yaml", {"links.0.latency=1"}, "links[0].latency", "unknown key (expected one of: between"},
    {"paper-sim-delay17.yaml", {"links.0.between=[1, 9]"}, "links[0].between[1]", "no agent has id 9"},
    {"paper-sim-delay17.yaml", {"links.0.between=[1, 1]"}, "links[0]", "self-loop"},
    {"paper-sim-delay17.yaml", {"links.0.from=1"}, "links[0]", "set between or from/to, not both"},
    {"paper-sim-delay17.yaml", {"links.0.delay={offset: 0.1, terms: [{amplitude: 0.5, omega: 1}]}"},
     "links[0].delay", "negative"},
    {"paper-sim-delay17.yaml", {"links.0.delay.terms.0.omega=~"}, "links[0].delay.terms[0]",
     "missing required key 'omega'"},
    {"paper-sim-delay17.yaml", {"links.0.delay={trace: nothing.csv}"}, "links[0].delay.trace", "cannot read"},
    {"paper-sim-delay17.yaml", {"links.0.jitter={kind: lognormal, scale: 0.005, bound: 0.015}"},
     "links[0].jitter.kind", "expected uniform, normal or pareto, got 'lognormal'"},
    {"paper-sim-delay17.yaml", {"links.0.jitter={kind: uniform, scale: 0, bound: 0.02}"}, "links[0].jitter.scale",
     "expected a positive number, got 0"},
    {"paper-sim-delay17.yaml", {"links.0.jitter={kind: uniform, scale: 0.01, bound: -1}"}, "links[0].jitter.bound",
     "expected a positive number"},
    {"paper-sim-delay17.yaml", {"links.0.jitter={kind: pareto, scale: 0.01, bound: 0.1, shape: 0}"},
     "links[0].jitter.shape", "expected a positive number"},
    {"paper-sim-delay17.yaml", {"links.0.jitter={kind: normal, scale: 0.005, bound: 0.015, correlation: 1.5}"},
     "links[0].jitter.correlation", "expected a value in [0, 1)"},
    {"paper-sim-delay17.yaml", {"links.0.jitter={kind: normal, bound: 0.015}"}, "links[0].jitter",
     "missing required key 'scale'"},
    {"paper-sim-delay17.yaml", {"links.0.loss={kind: bernoulli, probability: 2}"}, "links[0].loss.probability",
     "expected a probability in [0, 1]"},
    {"paper-sim-delay17.yaml", {"links.0.loss={kind: bernoulli}"}, "links[0].loss",
     "missing required key 'probability'"},
    {"paper-sim-delay17.yaml", {"links.0.loss={kind: gilbert_elliott, good_to_bad: 0.1}"}, "links[0].loss",
     "missing required key 'bad_to_good'"},
    {"paper-sim-delay17.yaml",
     {"links.0.loss={kind: gilbert_elliott, good_to_bad: 0.1, bad_to_good: 0.5, loss_in_bad: 1.5}"},
     "links[0].loss.loss_in_bad", "expected a probability in [0, 1]"},
    {"paper-sim-delay17.yaml", {"links.0.duplicate=-0.5"}, "links[0].duplicate", "expected a probability in [0, 1]"},
    {"paper-sim-delay17.yaml", {"links.0.reorder={probability: 1.5, delay: 0.02}"}, "links[0].reorder.probability",
     "expected a probability in [0, 1]"},
    {"paper-sim-delay17.yaml", {"links.0.reorder={probability: 0.1, delay: 0}"}, "links[0].reorder.delay",
     "expected a positive number, got 0"},
    {"paper-sim-delay17.yaml", {"links.0.reorder={probability: 0.1}"}, "links[0].reorder",
     "missing required key 'delay'"},
    {"paper-sim-delay17.yaml", {"links.0.faults=[{kind: down, start: 0.1, end: 0.2}, {kind: down, start: 0.3, end: 0.2}]"},
     "links[0].faults[1].end", "expected end >= start"},
    {"paper-sim-delay17.yaml", {"links.0.faults=[{kind: delay_step, start: 0.1, end: 0.2, extra_delay: -1}]"},
     "links[0].faults[0].extra_delay", "expected a delay >= 0"},
    {"paper-sim-delay17.yaml", {"links.0.faults=[{kind: delay_step, start: 0.1, end: 0.2}]"}, "links[0].faults[0]",
     "missing required key 'extra_delay'"},
    {"paper-sim-delay17.yaml", {"links.0.faults=[{kind: flap, start: 0.1, end: 0.2}]"}, "links[0].faults[0].kind",
     "expected down or delay_step, got 'flap'"},
    {"paper-sim-delay17.yaml", {"links.0.seed=-3"}, "links[0].seed", "expected an integer >= 0"},
    {"paper-sim-delay17.yaml", {"links.0.d=0"}, "links[0].d", "expected a positive number"},
    // A link's jitter buffer: netem::check.
    {"paper-sim-delay17.yaml", {"links.0.buffer={playout_delay: -0.1}"}, "links[0].buffer.playout_delay",
     "expected a delay >= 0"},
    {"paper-sim-delay17.yaml", {"links.0.buffer={adaptive: true, max_rate: 1.2}"}, "links[0].buffer.max_rate",
     "eq. 22"},
    {"paper-sim-delay17.yaml", {"links.0.buffer={window: 0}"}, "links[0].buffer.window", "expected a positive window"},
    {"paper-sim-delay17.yaml", {"links.0.buffer={max_age: 0}"}, "links[0].buffer.max_age", "expected a positive age"},
    {"paper-sim-delay17.yaml", {"links.0.buffer={interpolate: true}"}, "links[0].buffer.interpolate",
     "needs a playout_delay > 0"},
    {"paper-sim-delay17.yaml", {"links.0.buffer={arrival_order: true, playout_delay: 0.1}"},
     "links[0].buffer.arrival_order", "no playout_delay"},
    {"paper-sim-delay17.yaml", {"links.0.buffer={size: 3}"}, "links[0].buffer.size",
     "unknown key (expected one of: playout_delay, adaptive, window, max_rate, max_age, interpolate, arrival_order)"},
    // Generated links: their defaults are a link's settings.
    {"fleet-ring-16.yaml", {"topology.link_defaults.jitter={kind: uniform, scale: 0.01, bound: 0.02, correlation: 1}"},
     "topology.link_defaults.jitter.correlation", "expected a value in [0, 1)"},
    {"fleet-ring-16.yaml", {"topology.link_defaults.between=[1, 2]"}, "topology.link_defaults.between",
     "unknown key (expected one of: delay, jitter, loss, duplicate, reorder, faults, seed, buffer, d, spread)"},
    {"fleet-ring-16.yaml", {"fleet.count=0"}, "fleet.count", "expected 1 to 1024 agents, got 0"},
    {"fleet-ring-16.yaml", {"topology={type: torus, rows: 16, cols: 268435457}"}, "topology.rows",
     "expected rows * cols = the agent count 16, got 16 * 268435457 = 4294967312"},
    {"fleet-ring-16.yaml", {"topology={type: torus, rows: 65536, cols: 65536}"}, "topology.rows",
     "got 65536 * 65536 = 4294967296"},
    // The operator: OperatorSpec::check and the rules that span its fields.
    {"operator-target.yaml", {"operator.agent=99"}, "operator.agent", "no agent has id 99"},
    {"operator-target.yaml", {"operator.mode=drag"}, "operator.mode", "expected target or force, got 'drag'"},
    {"operator-target.yaml", {"operator.force={stiffness: 10}"}, "operator.force", "expected only with mode: force"},
    {"operator-force.yaml", {"operator.force.damping=-1"}, "operator.force.damping", "expected a damping >= 0"},
    {"operator-force.yaml", {"operator.force.stiffness=0"}, "operator.force.stiffness", "expected a positive stiffness"},
    {"operator-force.yaml", {"operator.followers.share=true"}, "operator.followers.share",
     "expected false with mode: force"},
    {"operator-target.yaml", {"operator.limits.speed=0"}, "operator.limits.speed", "expected a positive speed"},
    {"operator-target.yaml", {"operator.limits.rate=100000"}, "operator.limits.rate",
     "expected commands per second in [0, 1/dt"},
    {"operator-target.yaml", {"operator.limits.workspace.min=[2, 2]"}, "operator.limits.workspace.max",
     "expected max > min on every axis"},
    {"operator-target.yaml", {"operator.limits.workspace.min=[0.9, 0.6, 0.1]"}, "operator.limits.workspace.min",
     "expected 2 numbers (one per task axis), got 3"},
    {"operator-target.yaml", {"operator.limits.workspace.min=[0, 0]"}, "operator.limits.workspace",
     "out of reach of agent"},
    {"operator-target.yaml", {"operator.limits.burst=3"}, "operator.limits.burst",
     "unknown key (expected one of: speed, rate, workspace)"},
    {"operator-target.yaml", {"operator.smoothing=0.0001"}, "operator.smoothing", "expected a time constant >= 2 dt"},
    {"operator-target.yaml", {"operator.followers.smoothing=0"}, "operator.followers.smoothing",
     "expected a time constant >= 2 dt"},
    {"operator-target.yaml", {"operator.link.loss={kind: bernoulli, probability: 3}"},
     "operator.link.loss.probability", "expected a probability in [0, 1]"},
    {"operator-target.yaml", {"operator.link.buffer={adaptive: true}"}, "operator.link.buffer",
     "unknown key (expected one of: delay, jitter, loss, duplicate, reorder, faults, seed)"},
    {"operator-target.yaml", {"operator.trace=missing.csv"}, "operator.trace", "expected an operator.csv"},
};

TEST(BadInput, EveryMessageNamesTheFileAndTheField) {
  for (const BadInput& bad : kBadInputs) {
    const std::string file = test::scenario_path(bad.scenario);
    const std::string where = file + ": " + bad.field + ": ";
    std::string set;
    for (const std::string& s : bad.set) set += " --set " + s;
    try {
      load_scenario(file, bad.set);
      ADD_FAILURE() << bad.scenario << set << ": accepted";
    } catch (const ConfigError& e) {
      const std::string message = e.what();
      EXPECT_EQ(message.rfind(where, 0), 0u) << bad.scenario << set << ": expected '" << where << "...', got: " << message;
      EXPECT_NE(message.find(bad.expected), std::string::npos)
          << bad.scenario << set << ": '" << bad.expected << "' not in: " << message;
    }
  }
}

// The obstacle count is bounded before the obstacles are read (hostile input): kMaxObstacles (64)
// is accepted, one more refused naming the limit.
TEST(BadInput, ObstacleCountIsBounded) {
  const std::string file = test::scenario_path("paper-sim-sync.yaml");
  const auto with = [](int count) {
    std::string obstacles;
    for (int i = 0; i < count; ++i) obstacles += std::string(i ? ", " : "") + "{shape: sphere, centre: [5, 5], radius: 0.1}";
    return "agents.0.subtask={type: obstacle_avoidance, gain: 1, clearance: 0.1, influence: 0.5, obstacles: [" +
           obstacles + "]}";
  };
  EXPECT_EQ(load_scenario(file, {with(64)}).agents[0].gains.subtasks[0].obstacles.size(), 64u);
  try {
    load_scenario(file, {with(65)});
    ADD_FAILURE() << "65 obstacles accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(file + ": agents[0].subtask.obstacles: expected at most 64 obstacles "
                                          "(kMaxObstacles), got 65", 0), 0u) << e.what();
  }
}

// The reorder rule, both sides (docs/scenarios.md): a delay > 0 whenever samples are held back;
// with no reordering a delay of 0 holds nothing back and is accepted.
TEST(BadInput, ReorderNeedsADelayOnlyWhenItHoldsSamplesBack) {
  const std::string file = test::scenario_path("paper-sim-delay17.yaml");
  EXPECT_NO_THROW(load_scenario(file, {"links.0.reorder={probability: 0, delay: 0}"}));
  EXPECT_NO_THROW(load_scenario(file, {"links.0.reorder={probability: 0.1, delay: 0.02}"}));
  EXPECT_THROW(load_scenario(file, {"links.0.reorder={probability: 0.1, delay: 0}"}), ConfigError);
  EXPECT_THROW(load_scenario(file, {"links.0.reorder={probability: 0, delay: -0.1}"}), ConfigError);
}

}  // namespace
}  // namespace tasksync
