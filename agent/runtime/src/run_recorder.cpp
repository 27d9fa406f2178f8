#include "tasksync/runtime/run_recorder.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>

#include "tasksync/runtime/live_scene.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync {

int max_dof(const Scenario& s) {
  int n = 0;
  for (const AgentSpec& a : s.agents) n = std::max(n, a.plant.dof());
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
      graph_(scenario.graph()),
      metrics_(scenario),
      csv_(created(out_dir, "timeseries.csv"), scenario.trajectory.dim(), max_dof(scenario),
           max_parameters(scenario)),
      links_csv_(std::fopen((out_dir / "links.csv").string().c_str(), "w")),
      samples_(scenario.agents.size()) {
  if (!links_csv_) throw std::runtime_error((out_dir / "links.csv").string() + ": cannot create the file");
  std::fprintf(links_csv_, "t,from,to,delay_configured,delay_effective\n");
  // What the replay page (docs/live-view.md) draws the arms from.
  std::ofstream scene(out_dir / "scene.json");
  scene << live_scene(scenario).dump() << "\n";
  if (!scene) throw std::runtime_error((out_dir / "scene.json").string() + ": write failed");
  if (scenario.operator_spec.enabled()) {
    const std::string path = (out_dir / "operator.csv").string();
    operator_csv_ = std::fopen(path.c_str(), "w");
    if (!operator_csv_) throw std::runtime_error(path + ": cannot create the file");
    std::fputs(operator_csv_header(scenario.trajectory.dim()).c_str(), operator_csv_);
  }
}

RunRecorder::~RunRecorder() {
  if (links_csv_) std::fclose(links_csv_);
  if (operator_csv_) std::fclose(operator_csv_);
}

void RunRecorder::record_operator(const StepTelemetry& leader) {
  if (!leader.present) return;
  operator_counts_ = leader.operator_counts;
  const OperatorReceipt& receipt = leader.operator_receipt;
  if (!receipt.applied) return;
  std::fputs(operator_csv_row(leader.step, leader.t, receipt).c_str(), operator_csv_);
  if (receipt.wall_applied_ns > 0 && receipt.wall_send_ns > 0) {
    operator_latency_.add(1e-9 * static_cast<double>(receipt.wall_applied_ns - receipt.wall_send_ns));
  }
}

nlohmann::json RunRecorder::operator_summary() const {
  const OperatorSpec& op = scenario_.operator_spec;
  const OperatorCounts& c = operator_counts_;
  const auto seconds = [](double v) { return std::isnan(v) ? nlohmann::json(nullptr) : nlohmann::json(v); };
  return {{"agent", scenario_.agents[op.agent].id},
          {"replayed", !op.trace.empty()},
          {"delay_configured_mean", op.link.delay.mean()},
          {"received", c.received},
          {"lost", c.lost},
          {"applied", c.applied},
          {"nonfinite_dropped", c.nonfinite},
          {"flood_dropped", c.flood},
          {"clamped", c.clamped},
          {"rate_limited", c.rate_limited},
          {"latency_p50", seconds(operator_latency_.quantile(0.5))},
          {"latency_p99", seconds(operator_latency_.quantile(0.99))}};
}

void RunRecorder::record(std::span<const StepTelemetry> agents) {
  const long k = agents.front().step;
  const bool row = k % scenario_.sample_every() == 0 || k == scenario_.steps();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const StepTelemetry& a = agents[i];
    samples_[i] = {a.x, a.xd, a.q, a.det_jjt, a.present};
    if (!row || !a.present) continue;
    csv_.write({a.t, a.agent, a.x, a.xd, a.q, a.det_jjt, a.r, a.jt_tau, a.theta_hat});
    // The configured delay at this receiving time (with delay steps) beside what tau used.
    const std::vector<int>& incoming = graph_.incoming(static_cast<int>(i));
    for (int slot = 0; slot < static_cast<int>(incoming.size()); ++slot) {
      const LinkSpec& link = scenario_.links[incoming[slot]];
      double configured = link.delay().at(a.t);
      for (const netem::LinkFault& f : link.model.faults) {
        if (f.kind == netem::LinkFault::Kind::kDelayStep && a.t >= f.start && a.t <= f.end) configured += f.extra_delay;
      }
      const double effective = a.effective_delay[slot];
      std::fprintf(links_csv_, "%.6f,%d,%d,%.9g,", a.t, scenario_.agents[link.from].id, a.agent, configured);
      if (!std::isnan(effective)) std::fprintf(links_csv_, "%.9g", effective);
      std::fputc('\n', links_csv_);
    }
  }
  if (operator_csv_) record_operator(agents[scenario_.operator_spec.agent]);
  metrics_.record_step(agents.front().t, samples_);
  ++recorded_;
}

nlohmann::json RunRecorder::finish(nlohmann::json run_keys, double wall_seconds, const SummaryAdditions& additions) {
  // A file that could not be written (a full disk) fails the run, and summary.json, written
  // last, says which: a script reading it learns why the run has no complete outputs.
  std::string write_failed;
  const auto failed = [&](const std::string& what) { write_failed += (write_failed.empty() ? "" : "; ") + what; };
  try {
    csv_.close();
  } catch (const std::runtime_error& e) {
    failed(e.what());
  }
  const auto close = [&](std::FILE*& file, const char* name) {
    if (!file) return;
    if (std::ferror(file) != 0 || std::fclose(file) != 0) failed((out_dir_ / name).string() + ": write failed");
    file = nullptr;
  };
  close(links_csv_, "links.csv");
  close(operator_csv_, "operator.csv");
  nlohmann::json summary = {{"scenario", scenario_.name},  {"scenario_file", scenario_.file},
                            {"duration", scenario_.duration}, {"dt", scenario_.dt},
                            {"steps", recorded_},             {"sync_law", to_string(scenario_.law)},
                            {"Ks", scenario_.ks}};
  summary.update(run_keys);
  if (!write_failed.empty()) {
    const std::string before = summary.value("error", std::string());
    summary["status"] = "failed";
    summary["error"] = before.empty() ? write_failed : before + "; " + write_failed;
  }
  // Provenance (docs/provenance.md): what code and which resolved scenario made this output.
  summary["tasksync_version"] = build_info().version;
  summary["git_revision"] = build_info().revision_label();
  summary["scenario_sha256"] = scenario_.scenario_sha256;
  summary["seed"] = scenario_.seed;
  // The CSVs' provenance beside them, so that every CSV reader parses them as before.
  nlohmann::ordered_json provenance = {{"files", {"summary.json", "timeseries.csv", "links.csv"}}};
  for (const char* key : {"run_id", "tasksync_version", "git_revision", "scenario_sha256", "seed"}) {
    provenance[key] = summary.at(key);
  }
  const auto provenance_path = out_dir_ / "provenance.json";
  std::ofstream provenance_file(provenance_path);
  provenance_file << provenance.dump(2) << '\n';
  if (!provenance_file) throw std::runtime_error(provenance_path.string() + ": write failed");
  summary.update(metrics_.summary());
  if (scenario_.operator_spec.enabled()) summary["operator"].update(operator_summary());
  for (const auto& [id, keys] : additions.agents.items()) summary["agents"][id].update(keys);
  for (std::size_t k = 0; k < additions.links.size(); ++k) summary["links"][k].update(additions.links[k]);
  summary["wall_seconds"] = wall_seconds;
  const auto path = out_dir_ / "summary.json";
  std::ofstream file(path);
  file << summary.dump(2) << '\n';
  if (!file) throw std::runtime_error(path.string() + ": write failed");
  if (!write_failed.empty()) throw std::runtime_error(write_failed);
  return summary;
}

}  // namespace tasksync
