#include "tasksync/runtime/simulator.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <memory>

#include "tasksync/netem/sample_history.hpp"
#include "tasksync/runtime/agent_core.hpp"
#include "tasksync/runtime/run_metrics.hpp"
#include "tasksync/runtime/timeseries_writer.hpp"

namespace tasksync {
namespace {

const char* to_string(StepStatus status) {
  switch (status) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kSingular: return "the arm reached a singular configuration (det(J J^T) ~ 0)";
    case StepStatus::kNonFinite: return "the state diverged (non-finite values)";
  }
  return "?";
}

/// Samples each sender must keep: its longest outgoing delay in steps, plus interpolation margin.
std::vector<std::size_t> history_capacities(const Scenario& s) {
  std::vector<std::size_t> capacity(s.agents.size(), 2);
  for (const LinkSpec& l : s.links) {
    const auto needed = static_cast<std::size_t>(std::ceil(l.delay.upper_bound() / s.dt)) + 3;
    capacity[l.from] = std::max(capacity[l.from], needed);
  }
  return capacity;
}

}  // namespace

SimulationResult run_simulation(const Scenario& s, const std::filesystem::path& out_dir,
                                const std::function<void(const SimulationProgress&)>& progress) {
  const auto wall_start = std::chrono::steady_clock::now();
  std::filesystem::create_directories(out_dir);

  std::vector<std::unique_ptr<AgentCore>> agents;
  int max_dof = 0, max_params = 0;
  for (const AgentSpec& spec : s.agents) {
    agents.push_back(std::make_unique<AgentCore>(spec, s.substeps));
    max_dof = std::max(max_dof, agents.back()->model().dof());
    max_params = std::max(max_params, agents.back()->regressor().parameter_count());
  }
  const int m = s.trajectory.dim();
  std::vector<netem::SampleHistory<VecX>> histories;
  for (std::size_t capacity : history_capacities(s)) histories.emplace_back(capacity);
  const CommunicationGraph graph = s.graph();

  // Preallocated per-agent neighbour inputs, one slot per incoming link.
  std::vector<std::vector<NeighbourOutput>> inputs(agents.size());
  for (std::size_t i = 0; i < agents.size(); ++i) {
    for (int link : graph.incoming(static_cast<int>(i))) {
      inputs[i].push_back({VecX::Zero(m), s.links[link].d * s.links[link].d});
    }
  }

  RunMetrics metrics(s);
  std::vector<AgentSample> samples(agents.size());
  TimeseriesWriter csv((out_dir / "timeseries.csv").string(), m, max_dof, max_params);

  SimulationResult result;
  const long steps = s.steps();
  const long sample_every = s.sample_every();
  long recorded = 0;  // control steps whose outputs are in the metrics
  for (long k = 0; k <= steps; ++k) {
    const double t = k * s.dt;
    const TrajectorySample desired = s.trajectory.at(t);
    // Phase 1: every agent's output r_i(t_k), published into its history.
    for (std::size_t i = 0; i < agents.size() && result.ok; ++i) {
      const StepStatus status = agents[i]->compute_output(desired);
      if (status != StepStatus::kOk) {
        result.ok = false;
        result.error = "agent " + std::to_string(agents[i]->id()) + " at t = " + std::to_string(t) +
                       " s: " + to_string(status);
      }
      histories[i].push(t, agents[i]->state().r);
    }
    if (!result.ok) break;
    // Phase 2: tau_i from r_j(t - T_ji(t)), then u.
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const std::vector<int>& incoming = graph.incoming(static_cast<int>(i));
      for (std::size_t slot = 0; slot < incoming.size(); ++slot) {
        const int link = incoming[slot];
        const LinkSpec& spec = s.links[link];
        const double send_time = t - spec.delay.at(t);
        inputs[i][slot].r = histories[spec.from].at(send_time);  // r_j(0) before t = 0
        metrics.record_delay(link, t - std::max(send_time, 0.0));
      }
      agents[i]->compute_torque(s.law, s.ks, inputs[i]);
    }
    for (std::size_t i = 0; i < agents.size(); ++i) {
      const ControllerState& st = agents[i]->state();
      samples[i] = {st.x, agents[i]->arm().q, st.det_jjt};
      if (k % sample_every == 0 || k == steps) {
        csv.write({t, agents[i]->id(), st.x, desired.x, agents[i]->arm().q, st.det_jjt, st.r,
                   st.jt_tau, st.theta_hat});
      }
    }
    metrics.record_step(t, samples, desired.x);
    ++recorded;
    if (progress && k % 500 == 0) progress({t, s.duration, metrics.worst_sync_error()});
    if (k == steps) break;
    for (auto& agent : agents) agent->advance(s.dt);
  }
  csv.close();
  for (std::size_t l = 0; l < s.links.size(); ++l) {
    // In-process delivery: every sample sent is received, none lost or reordered.
    LinkCounts& counts = metrics.link_counts(static_cast<int>(l));
    counts.sent = counts.received = recorded;
  }

  nlohmann::json summary = {
      {"scenario", s.name},
      {"scenario_file", s.file},
      {"mode", "sim"},
      {"clock", "virtual"},
      {"status", result.ok ? "ok" : "failed"},
      {"duration", s.duration},
      {"dt", s.dt},
      {"steps", recorded},
      {"sync_law", to_string(s.law)},
      {"Ks", s.ks},
  };
  if (!result.ok) summary["error"] = result.error;
  summary.update(metrics.summary());
  summary["wall_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::ofstream file(out_dir / "summary.json");
  file << summary.dump(2) << '\n';
  if (!file) throw std::runtime_error((out_dir / "summary.json").string() + ": write failed");
  result.summary = std::move(summary);
  return result;
}

}  // namespace tasksync
