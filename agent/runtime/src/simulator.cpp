#include "tasksync/runtime/simulator.hpp"

#include <chrono>
#include <memory>

#include "tasksync/runtime/agent_node.hpp"
#include "tasksync/scenario/provenance.hpp"
#include "tasksync/runtime/run_recorder.hpp"

namespace tasksync {

const char* describe(StepStatus status) {
  switch (status) {
    case StepStatus::kOk: return "ok";
    case StepStatus::kSingular: return "the arm reached a singular configuration (det(J J^T) ~ 0)";
    case StepStatus::kNonFinite: return "the state diverged (non-finite values)";
  }
  return "?";
}

SimulationResult run_simulation(const Scenario& s, const std::filesystem::path& out_dir,
                                const std::function<void(const SimulationProgress&)>& progress,
                                const std::string& run_id) {
  const auto wall_start = std::chrono::steady_clock::now();
  RunRecorder recorder(s, out_dir);
  std::vector<std::unique_ptr<AgentNode>> nodes;
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i), Pacing::kLockStep));
  }
  std::vector<OutputSample> outputs(nodes.size());
  std::vector<StepTelemetry> telemetry(nodes.size());

  SimulationResult result;
  const long steps = s.steps();
  long k = 0;
  try {
    for (; k <= steps && result.ok; ++k) {
      // Phase 1: every agent's r_i(t_k), handed to its neighbours in memory.
      for (std::size_t i = 0; i < nodes.size() && result.ok; ++i) {
        const StepStatus status = nodes[i]->begin_step(k, outputs[i]);
        if (status != StepStatus::kOk) {
          result.ok = false;
          result.error = "agent " + std::to_string(nodes[i]->id()) + " at t = " + std::to_string(k * s.dt) +
                         " s: " + describe(status);
        }
      }
      if (!result.ok) break;
      for (auto& node : nodes) node->receive_all(outputs);
      // Phase 2: tau_i from r_j(t - T_ji(t)), u, telemetry, advance.
      for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i]->finish_step(k, k == steps, telemetry[i]);
      recorder.record(telemetry);
      if (progress && k % 500 == 0) progress({k * s.dt, s.duration, recorder.metrics().worst_sync_error()});
    }
  } catch (const std::exception& e) {  // whatever stopped it, the run says so in summary.json
    result.ok = false;
    result.error = "at t = " + std::to_string(static_cast<double>(k) * s.dt) + " s: " + e.what();
  }
  // In memory every sample sent is received: `sent` is what the sender published.
  const long sent = recorder.steps_recorded();
  for (const auto& node : nodes) {
    for (const IncomingLink& link : node->links()) {
      LinkResult result = link.result();
      result.sent = sent;
      recorder.set_link_result(link.link(), result);
    }
  }
  nlohmann::json run_keys = {{"mode", "sim"},
                             {"clock", "virtual"},
                             {"status", result.ok ? "ok" : "failed"},
                             {"run_id", run_id.empty() ? derive_run_id(s) : run_id}};
  if (!result.ok) run_keys["error"] = result.error;
  result.summary = recorder.finish(run_keys,
                                   std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count());
  return result;
}

}  // namespace tasksync
