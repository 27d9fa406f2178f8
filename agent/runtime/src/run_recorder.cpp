#include "tasksync/runtime/run_recorder.hpp"

#include <fstream>

namespace tasksync {

int max_dof(const Scenario& s) {
  int n = 0;
  for (const AgentSpec& a : s.agents) n = std::max(n, static_cast<int>(a.links.size()));
  return n;
}

int max_parameters(const Scenario& s) {
  int p = 0;
  for (const AgentSpec& a : s.agents) p = std::max(p, static_cast<int>(a.theta_hat0.size()));
  return p;
}

namespace {
std::string created(const std::filesystem::path& dir, const char* name) {
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}
}  // namespace

RunRecorder::RunRecorder(const Scenario& scenario, const std::filesystem::path& out_dir)
    : scenario_(scenario),
      out_dir_(out_dir),
      metrics_(scenario),
      csv_(created(out_dir, "timeseries.csv"), scenario.trajectory.dim(), max_dof(scenario),
           max_parameters(scenario)),
      samples_(scenario.agents.size()) {}

void RunRecorder::record(std::span<const StepTelemetry> agents) {
  const long k = agents.front().step;
  const bool row = k % scenario_.sample_every() == 0 || k == scenario_.steps();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const StepTelemetry& a = agents[i];
    samples_[i] = {a.x, a.q, a.det_jjt};
    if (row) csv_.write({a.t, a.agent, a.x, a.xd, a.q, a.det_jjt, a.r, a.jt_tau, a.theta_hat});
  }
  metrics_.record_step(agents.front().t, samples_, agents.front().xd);
  ++recorded_;
}

nlohmann::json RunRecorder::finish(nlohmann::json run_keys, double wall_seconds) {
  csv_.close();
  nlohmann::json summary = {{"scenario", scenario_.name},  {"scenario_file", scenario_.file},
                            {"duration", scenario_.duration}, {"dt", scenario_.dt},
                            {"steps", recorded_},             {"sync_law", to_string(scenario_.law)},
                            {"Ks", scenario_.ks}};
  summary.update(run_keys);
  summary.update(metrics_.summary());
  summary["wall_seconds"] = wall_seconds;
  const auto path = out_dir_ / "summary.json";
  std::ofstream file(path);
  file << summary.dump(2) << '\n';
  if (!file) throw std::runtime_error(path.string() + ": write failed");
  return summary;
}

}  // namespace tasksync
