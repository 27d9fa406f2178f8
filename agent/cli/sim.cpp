// `tasksync sim SCENARIO`: every agent in one process, the reference.

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "summary_print.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/runtime/simulator.hpp"

namespace tasksync::cli {
namespace {

int simulate(const std::string& file, const std::vector<std::string>& overrides, std::string out,
             const std::string& run_id) {
  const Scenario s = load_scenario(file, overrides);
  for (const std::string& w : s.warnings) log::warn(w);
  if (out.empty()) out = "runs/" + s.name;
  const bool live = isatty(STDERR_FILENO);
  const auto progress = [live](const SimulationProgress& p) {
    if (!live) return;
    std::fprintf(stderr, "\r  t = %6.2f / %.2f s   worst sync error %.4f m ", p.t, p.duration,
                 p.worst_sync_error);
  };
  const SimulationResult result = run_simulation(s, out, progress, run_id);
  if (live) std::fprintf(stderr, "\r%60s\r", "");
  print_summary(result.summary, out);
  if (!result.ok) {
    log::error("run failed: " + result.error);
    return kExitFailed;
  }
  return 0;
}

}  // namespace

void add_sim_command(CLI::App& app, Commands& commands) {
  struct Options {
    std::string scenario, out, run_id;
    std::vector<std::string> overrides;
  };
  const auto o = std::make_shared<Options>();
  CLI::App* sim = app.add_subcommand("sim", "run every agent in one process (the reference)");
  sim->add_option("scenario", o->scenario, "scenario YAML file")->required();
  sim->add_option("--out", o->out, "output directory (default runs/<scenario name>)");
  sim->add_option("--set", o->overrides, "override a scenario key: key.path=value (repeatable)");
  sim->add_option("--run-id", o->run_id, "the run's id in summary.json (default: derived from the resolved scenario)");
  commands.push_back({sim, [o] { return simulate(o->scenario, o->overrides, o->out, o->run_id); }, [] { return "sim"; }});
}

}  // namespace tasksync::cli
