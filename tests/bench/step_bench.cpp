// Micro-benchmarks of one agent's control step and its parts, on the paper's Table I arms as
// deploy/scenarios/paper-sim-delay25.yaml sets them up (agent 1: 3 links, agent 2: 2 links).
// The argument of every benchmark is the number of links. deploy/bench.sh runs them and
// docs/performance.md records the results and the targets.

#include <benchmark/benchmark.h>

#include <array>
#include <cstdlib>
#include <memory>
#include <stdexcept>
#include <string>

#include "tasksync/plant/kdl_reference.hpp"
#include "tasksync/runtime/agent_core.hpp"

namespace tasksync {
namespace {

const Scenario& scenario() {
  static const Scenario s = [] {
    const char* dir = std::getenv("TASKSYNC_SCENARIOS");
    return load_scenario(std::string(dir ? dir : TASKSYNC_SCENARIO_DIR) + "/paper-sim-delay25.yaml");
  }();
  return s;
}

/// The scenario's first agent with `links` joints (agent 1 for 3, agent 2 for 2).
const AgentSpec& agent_with(int links) {
  for (const AgentSpec& spec : scenario().agents) {
    if (spec.plant.dof() == links) return spec;
  }
  throw std::invalid_argument("paper-sim-delay25.yaml: no agent with " + std::to_string(links) +
                              " links");
}

/// Two neighbours, as every agent has on the paper's ring; their outputs are held constant.
std::array<NeighbourOutput, 2> two_neighbours() {
  const double d = scenario().links.front().d;
  VecX r_a(2), r_b(2);
  r_a << 0.01, -0.02;
  r_b << -0.015, 0.005;
  return {NeighbourOutput{r_a, d * d}, NeighbourOutput{r_b, d * d}};
}

/// One full agent step at 1 kHz: compute_output + compute_torque (eq. 25, two neighbours) +
/// advance (eq. 9 and one RK4 step). The agent starts from the scenario's initial state and is
/// rebuilt, untimed, after every 20 s of simulated time so it stays on the paper's trajectory.
void BM_AgentStep(benchmark::State& bench) {
  const Scenario& s = scenario();
  const AgentSpec& spec = agent_with(static_cast<int>(bench.range(0)));
  const auto neighbours = two_neighbours();
  const long steps_per_run = s.steps();
  auto agent = std::make_unique<AgentCore>(spec, s.substeps);
  long k = 0;
  for (auto _ : bench) {
    if (k == steps_per_run) {
      bench.PauseTiming();
      agent = std::make_unique<AgentCore>(spec, s.substeps);
      k = 0;
      bench.ResumeTiming();
    }
    const TrajectorySample desired = s.trajectory.at(k * s.dt);
    if (agent->compute_output(desired) != StepStatus::kOk) {
      bench.SkipWithError("the controller left its valid range");
      break;
    }
    agent->compute_torque(s.law, s.ks, neighbours);
    agent->advance(s.dt);
    benchmark::DoNotOptimize(agent->arm().q.data());
    ++k;
  }
}
BENCHMARK(BM_AgentStep)->ArgName("links")->Arg(2)->Arg(3);

/// Phase 1 of the controller alone (eq. 6/20, 7 and the regressor) at the initial state.
void BM_ControllerOutput(benchmark::State& bench) {
  const Scenario& s = scenario();
  const AgentCore agent(agent_with(static_cast<int>(bench.range(0))), s.substeps);
  const TrajectorySample desired = s.trajectory.at(0.0);
  ControllerState state = agent.state();
  for (auto _ : bench) {
    benchmark::DoNotOptimize(agent.controller().compute_output(agent.arm(), desired, state));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ControllerOutput)->ArgName("links")->Arg(2)->Arg(3);

/// One RK4 step of 1 ms of the plant (four forward-dynamics evaluations), from the initial state
/// under the controller's first torque.
void BM_PlantAdvance(benchmark::State& bench) {
  const Scenario& s = scenario();
  AgentCore agent(agent_with(static_cast<int>(bench.range(0))), s.substeps);
  agent.compute_output(s.trajectory.at(0.0));
  agent.compute_torque(s.law, s.ks, two_neighbours());
  const VecQ u = agent.state().u;
  ArmPlant plant(agent.model(), s.substeps);
  for (auto _ : bench) {
    ArmState arm = agent.arm();
    plant.advance(arm, u, s.dt);
    benchmark::DoNotOptimize(arm.q.data());
  }
}
BENCHMARK(BM_PlantAdvance)->ArgName("links")->Arg(2)->Arg(3);

/// Joint state of the dynamics comparisons: the initial angles, with non-zero rates so that the
/// Coriolis terms do work.
ArmState dynamics_state(const AgentSpec& spec) {
  ArmState arm{spec.q0, VecQ(spec.q0.size())};
  for (int k = 0; k < arm.qdot.size(); ++k) arm.qdot[k] = 0.3 - 0.2 * k;
  return arm;
}

/// Ground truth of the plant: M(q) and C(q, qdot) qdot + g(q) by the centre-of-mass Jacobians.
void BM_PlanarDynamics(benchmark::State& bench) {
  const AgentSpec& spec = agent_with(static_cast<int>(bench.range(0)));
  const PlanarArmModel model(spec.plant.links, spec.plant.gravity);
  const ArmState arm = dynamics_state(spec);
  for (auto _ : bench) {
    benchmark::DoNotOptimize(model.mass_matrix(arm.q));
    benchmark::DoNotOptimize(model.bias_torque(arm.q, arm.qdot));
  }
}
BENCHMARK(BM_PlanarDynamics)->ArgName("links")->Arg(2)->Arg(3);

/// The same quantities from KDL through KdlReference, as the tests and the Omni's ground truth
/// call it (Eigen <-> KDL copies into preallocated arrays).
void BM_KdlReferenceDynamics(benchmark::State& bench) {
  const AgentSpec& spec = agent_with(static_cast<int>(bench.range(0)));
  KdlReference kdl(PlanarArmModel(spec.plant.links, spec.plant.gravity));
  const ArmState arm = dynamics_state(spec);
  for (auto _ : bench) {
    benchmark::DoNotOptimize(kdl.mass_matrix(arm.q));
    benchmark::DoNotOptimize(kdl.coriolis(arm.q, arm.qdot));
    benchmark::DoNotOptimize(kdl.gravity(arm.q));
  }
}
BENCHMARK(BM_KdlReferenceDynamics)->ArgName("links")->Arg(2)->Arg(3);

/// The Omni's ground truth (KDL: mass matrix, one Newton-Euler pass) and its forward dynamics, as
/// RK4 calls it four times a step.
void BM_OmniForwardDynamics(benchmark::State& bench) {
  const OmniModel omni;
  VecQ q(3), qdot(3), u(3);
  q << 0.1, 1.8, 0.15;
  qdot << 0.3, -0.2, 0.1;
  u << 0.0, 0.05, 0.03;
  for (auto _ : bench) benchmark::DoNotOptimize(omni.forward_dynamics(q, qdot, u));
}
BENCHMARK(BM_OmniForwardDynamics);

/// KDL's ChainDynParam alone, with preallocated arguments: the solver's own cost.
void BM_KdlDynamics(benchmark::State& bench) {
  const AgentSpec& spec = agent_with(static_cast<int>(bench.range(0)));
  const PlanarArmModel model(spec.plant.links, spec.plant.gravity);
  const KDL::Chain chain = make_kdl_chain(model);  // ChainDynParam keeps a reference to it
  KDL::ChainDynParam dynamics(chain, KDL::Vector(0.0, -model.gravity(), 0.0));
  const ArmState arm = dynamics_state(spec);
  const auto n = static_cast<unsigned>(model.dof());
  KDL::JntArray q(n), qdot(n), coriolis(n), gravity(n);
  q.data = arm.q;
  qdot.data = arm.qdot;
  KDL::JntSpaceInertiaMatrix mass(n);
  for (auto _ : bench) {
    if (dynamics.JntToMass(q, mass) < 0 || dynamics.JntToCoriolis(q, qdot, coriolis) < 0 ||
        dynamics.JntToGravity(q, gravity) < 0) {
      bench.SkipWithError("KDL ChainDynParam failed");
      break;
    }
    benchmark::DoNotOptimize(mass.data.data());
    benchmark::DoNotOptimize(coriolis.data.data());
    benchmark::DoNotOptimize(gravity.data.data());
  }
}
BENCHMARK(BM_KdlDynamics)->ArgName("links")->Arg(2)->Arg(3);

}  // namespace
}  // namespace tasksync

BENCHMARK_MAIN();
