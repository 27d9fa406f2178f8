// tasksync: one binary, subcommands as DESIGN.md's contract lists them.
// Exit status: 0 done; 1 the run failed; 2 bad input (config, arguments).

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "tasksync/campaign/plan.hpp"
#include "tasksync/campaign/sweep.hpp"
#include "tasksync/distributed/agent_process.hpp"
#include "tasksync/distributed/coordinator.hpp"
#include "tasksync/distributed/introspection.hpp"
#include "tasksync/distributed/launcher.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/runtime/simulator.hpp"
#include "tasksync/version/build_info.hpp"

extern char** environ;

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;

std::string fixed(const nlohmann::json& value, int digits = 4) {
  if (value.is_null()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value.get<double>());
  return buffer;
}

void print_summary(const nlohmann::json& summary, const std::filesystem::path& out) {
  std::printf("scenario %s (%s, law %s, Ks %g): %s in %.2f s wall\n",
              summary["scenario"].get<std::string>().c_str(), summary["mode"].get<std::string>().c_str(),
              summary["sync_law"].get<std::string>().c_str(), summary["Ks"].get<double>(),
              summary["status"].get<std::string>().c_str(), summary["wall_seconds"].get<double>());
  std::printf("  %-6s %4s %14s %18s %12s %12s\n", "agent", "dof", "track_err_end", "track_err_max>10s",
              "detJJt(0)", "detJJt(end)");
  for (const auto& [id, a] : summary["agents"].items()) {
    std::printf("  %-6s %4d %14s %18s %12s %12s\n", id.c_str(), a["dof"].get<int>(),
                fixed(a["tracking_error_final"]).c_str(), fixed(a["tracking_error_max_after_10s"]).c_str(),
                fixed(a["det_JJt_initial"]).c_str(), fixed(a["det_JJt_final"]).c_str());
  }
  std::printf("  %-6s %14s %18s %18s\n", "pair", "sync_rms", "sync_rms>5s", "sync_max>10s");
  for (const auto& p : summary["pairs"]) {
    const std::string pair = std::to_string(p["a"].get<int>()) + "-" + std::to_string(p["b"].get<int>());
    std::printf("  %-6s %14s %18s %18s\n", pair.c_str(), fixed(p["sync_error_rms"]).c_str(),
                fixed(p["sync_error_rms_after_5s"]).c_str(), fixed(p["sync_error_max_after_10s"]).c_str());
  }
  std::printf("  sync settle time (all pairs < 1e-2 m): %s s\n", fixed(summary["sync_settle_time"]).c_str());
  std::printf("  %-6s %12s %14s %14s %10s %8s %8s %8s\n", "link", "T_mean [s]", "T^ p50 [s]", "delay p99 [s]",
              "max dT^/dt", "lost", "late", "invalid");
  for (const auto& l : summary["links"]) {
    const std::string link = std::to_string(l["from"].get<int>()) + "->" + std::to_string(l["to"].get<int>());
    std::printf("  %-6s %12s %14s %14s %10s %8ld %8ld %8ld\n", link.c_str(), fixed(l["delay_configured_mean"]).c_str(),
                fixed(l["effective_delay_p50"]).c_str(), fixed(l["delay_measured_p99"]).c_str(),
                fixed(l["effective_delay_rate_max"], 3).c_str(), l["lost"].get<long>(), l["late_dropped"].get<long>(),
                l["invalid"].get<long>());
  }
  if (summary.contains("loop")) {
    for (const auto& [id, loop] : summary["loop"].items()) {
      std::printf("  agent %s loop: lateness p50 %.0f us, p99 %.0f us, max %.0f us, %ld deadline misses%s\n", id.c_str(),
                  loop["lateness_p50"].get<double>() * 1e6, loop["lateness_p99"].get<double>() * 1e6,
                  loop["lateness_max"].get<double>() * 1e6, loop["deadline_misses"].get<long>(),
                  loop["sched_fifo"].get<bool>() ? "" : " (no SCHED_FIFO)");
    }
  }
  std::printf("outputs: %s/summary.json, %s/timeseries.csv\n", out.c_str(), out.c_str());
}

/// `check --json`: the resolved agents and links and the graph's facts (contract: docs/scenarios.md).
nlohmann::ordered_json check_json(const tasksync::Scenario& s, const tasksync::CommunicationGraph& graph) {
  nlohmann::ordered_json agents = nlohmann::ordered_json::array(), links = nlohmann::ordered_json::array();
  for (const tasksync::AgentSpec& a : s.agents) {
    agents.push_back({{"id", a.id}, {"plant", a.plant.type_name()}, {"dof", a.plant.dof()}});
  }
  for (const tasksync::LinkSpec& l : s.links) links.push_back({{"from", s.agents[l.from].id}, {"to", s.agents[l.to].id}});
  const std::optional<int> diameter = graph.diameter();
  return {{"name", s.name},
          {"file", s.file},
          {"agents", agents},
          {"links", links},
          {"balanced", graph.balanced()},
          {"strongly_connected", graph.strongly_connected()},
          {"lambda2", graph.algebraic_connectivity()},
          {"diameter", diameter ? nlohmann::ordered_json(*diameter) : nlohmann::ordered_json(nullptr)},
          {"law", tasksync::to_string(s.law)},
          {"duration", s.duration},
          {"dt", s.dt}};
}

enum class CheckOutput { kText, kJson, kResolved };

int check(const std::string& file, const std::vector<std::string>& overrides, CheckOutput output) {
  const tasksync::Scenario s = tasksync::load_scenario(file, overrides);
  if (!s.security_dir.empty()) tasksync::check_security_material(s);
  if (output == CheckOutput::kResolved) {
    for (const std::string& w : s.warnings) tasksync::log::warn(w);
    std::fputs(s.resolved_yaml.c_str(), stdout);
    return 0;
  }
  const tasksync::CommunicationGraph graph = s.graph();
  if (output == CheckOutput::kJson) {
    for (const std::string& w : s.warnings) tasksync::log::warn(w);
    std::printf("%s\n", check_json(s, graph).dump(2).c_str());
    return 0;
  }
  std::printf("%s: ok: scenario '%s', %zu agents, %zu directed links, law %s, %ld steps of %g s\n",
              file.c_str(), s.name.c_str(), s.agents.size(), s.links.size(),
              tasksync::to_string(s.law).c_str(), s.steps(), s.dt);
  std::printf("  agent ids:");  // deploy/netns/lan.sh places the agents by these
  for (const tasksync::AgentSpec& a : s.agents) std::printf(" %d", a.id);
  std::printf("\n");
  const std::optional<int> diameter = graph.diameter();
  std::printf("  graph: %sbalanced, %sstrongly connected, lambda2 %.6g, diameter %s\n", graph.balanced() ? "" : "not ",
              graph.strongly_connected() ? "" : "not ", graph.algebraic_connectivity(),
              diameter ? std::to_string(*diameter).c_str() : "- (not strongly connected)");
  for (const tasksync::LinkSpec& l : s.links) {
    std::printf("  link %d->%d: delay in [%.3f, %.3f] s, mean %.3f s, max dT/dt %.3f, d %.3f", s.agents[l.from].id,
                s.agents[l.to].id, l.delay().lower_bound(), l.delay().upper_bound(), l.delay().mean(),
                l.delay().rate_bound(), l.d);
    if (l.model.impaired()) {
      std::printf("; impaired: arrival delay in [%.3f, %.3f] s", l.model.min_delay(), l.model.max_delay());
    }
    if (l.buffer) {
      std::printf("; jitter buffer: %s playout %.3f s%s%s", l.buffer->arrival_order ? "arrival order," : l.buffer->adaptive ? "adaptive," : "fixed,",
                  l.buffer->playout_delay, l.buffer->interpolate ? ", interpolated" : "",
                  std::isfinite(l.buffer->max_age) ? ", age cap" : "");
    }
    std::printf("\n");
  }
  if (!s.security_dir.empty()) {
    std::printf("  DDS Security: on, material %s (coordinator and every agent checked)\n", s.security_dir.c_str());
  }
  for (const std::string& w : s.warnings) std::printf("  warning: %s\n", w.c_str());
  return 0;
}

/// A run id unique on this host: the topic prefix that keeps concurrent runs apart.
std::string fresh_run_id() {
  return "r" + std::to_string(getpid()) + "x" + std::to_string(tasksync::monotonic_ns() % 1000000007);
}

int launch(tasksync::LaunchOptions options) {
  const tasksync::Scenario s = tasksync::load_scenario(options.process.scenario_file, options.process.overrides);
  if (options.out_dir.empty()) options.out_dir = "runs/" + s.name;
  if (options.process.run_id.empty()) options.process.run_id = fresh_run_id();
  const int status = tasksync::run_launcher(options);
  const auto summary_file = options.out_dir / "summary.json";
  if (std::filesystem::exists(summary_file)) {
    std::ifstream in(summary_file);
    print_summary(nlohmann::json::parse(in), options.out_dir);
  }
  return status;
}

/// A plotting script of agent/report: installed beside this binary (bin/../share/tasksync), or,
/// for a binary that is still where the build put it, the source tree's.
std::string report_script(const std::string& name) {
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
  const std::filesystem::path installed = self.parent_path().parent_path() / TASKSYNC_INSTALLED_REPORT_DIR / name;
  if (std::filesystem::exists(installed)) return installed;
  if (self.parent_path() == std::filesystem::weakly_canonical(TASKSYNC_BUILD_DIR)) {
    return std::string(TASKSYNC_SOURCE_REPORT_DIR) + "/" + name;
  }
  throw std::runtime_error("the plotting script is not where it is installed: expected " + installed.string());
}

/// Runs one of the matplotlib scripts shipped in agent/report with `args`.
int run_report_script(const std::string& script, const std::vector<std::string>& args) {
  const char* python_env = std::getenv("TASKSYNC_PYTHON");
  // Debian's interpreter, where python3-matplotlib installs, unless told otherwise.
  const std::string python = python_env ? python_env : std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  auto run_child = [](const std::vector<std::string>& argv) {
    std::vector<char*> child_args;
    for (const std::string& a : argv) child_args.push_back(const_cast<char*>(a.c_str()));
    child_args.push_back(nullptr);
    pid_t pid = -1;
    if (posix_spawnp(&pid, child_args[0], nullptr, nullptr, child_args.data(), environ) != 0) return -1;
    int raw = 0;
    waitpid(pid, &raw, 0);
    return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  };
  if (run_child({python, "-c", "import matplotlib, numpy"}) != 0) {
    tasksync::log::error("needs matplotlib for " + python + ": apt-get install python3-matplotlib");
    return kExitFailed;
  }
  std::vector<std::string> argv{python, script};
  argv.insert(argv.end(), args.begin(), args.end());
  const int status = run_child(argv);
  return status == 0 ? 0 : status == kExitBadInput ? kExitBadInput : kExitFailed;
}

/// `tasksync report DIR [DIR2]`: the figures, by the matplotlib script shipped in agent/report.
int report(const std::vector<std::string>& dirs) {
  for (const std::string& dir : dirs) {
    if (!std::filesystem::exists(std::filesystem::path(dir) / "summary.json") ||
        !std::filesystem::exists(std::filesystem::path(dir) / "timeseries.csv")) {
      throw tasksync::ConfigError(dir + ": expected a run directory with summary.json and timeseries.csv");
    }
  }
  const char* script_env = std::getenv("TASKSYNC_REPORT_SCRIPT");
  return run_report_script(script_env ? script_env : report_script("tasksync_report.py"), dirs);
}

/// `tasksync sweep-report DIR [options]`: a campaign's figures (agent/report/tasksync_sweep_report.py).
int sweep_report(const std::vector<std::string>& args) {
  if (args.empty()) throw tasksync::ConfigError("sweep-report: expected a campaign directory");
  if (!std::filesystem::exists(std::filesystem::path(args.front()) / "campaign.sqlite")) {
    throw tasksync::ConfigError(args.front() + ": expected a campaign directory with campaign.sqlite");
  }
  const char* script_env = std::getenv("TASKSYNC_SWEEP_REPORT_SCRIPT");
  return run_report_script(script_env ? script_env : report_script("tasksync_sweep_report.py"), args);
}

int simulate(const std::string& file, const std::vector<std::string>& overrides, std::string out,
             const std::string& run_id) {
  const tasksync::Scenario s = tasksync::load_scenario(file, overrides);
  for (const std::string& w : s.warnings) tasksync::log::warn(w);
  if (out.empty()) out = "runs/" + s.name;
  const bool live = isatty(STDERR_FILENO);
  const auto progress = [live](const tasksync::SimulationProgress& p) {
    if (!live) return;
    std::fprintf(stderr, "\r  t = %6.2f / %.2f s   worst sync error %.4f m ", p.t, p.duration,
                 p.worst_sync_error);
  };
  const tasksync::SimulationResult result = tasksync::run_simulation(s, out, progress, run_id);
  if (live) std::fprintf(stderr, "\r%60s\r", "");
  print_summary(result.summary, out);
  if (!result.ok) {
    tasksync::log::error("run failed: " + result.error);
    return kExitFailed;
  }
  return 0;
}

/// The path of this binary, for the child processes a sweep starts.
std::string self_exe() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this binary (/proc/self/exe): " + error.message());
  return self.string();
}

int sweep(const std::string& target, const std::string& point, bool collect,
          tasksync::campaign::SweepOptions options) {
  if (!point.empty() && collect) throw tasksync::ConfigError("sweep: expected --point or --collect, not both");
  if (!point.empty()) {
    tasksync::campaign::run_point(target, point, self_exe());
    return 0;
  }
  if (collect) {
    std::printf("%s: %d points recorded\n", target.c_str(), tasksync::campaign::collect(target));
    return 0;
  }
  if (options.out_dir.empty()) throw tasksync::ConfigError("sweep " + target + ": expected --out DIR");
  const bool slurm_options = options.slurm.tasks > 0 || !options.slurm.sbatch_args.empty() || options.slurm.wait;
  if (slurm_options && options.executor != tasksync::campaign::Executor::kSlurm) {
    throw tasksync::ConfigError("sweep: --slurm-tasks, --slurm-args and --wait need --executor slurm");
  }
  options.campaign_file = target;
  options.self_exe = self_exe();
  return tasksync::campaign::run_sweep(options);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"tasksync: task-space synchronization of heterogeneous manipulators (Liu & Chopra)"};
  app.set_version_flag("--version", tasksync::version_text(), "print the version, git revision and libraries");
  app.require_subcommand(1);
  app.fallthrough();  // --log-level after the subcommand too
  std::string log_level = "info";
  app.add_option("--log-level", log_level, "lowest level written on stderr: error, warn, info, debug (default info)")
      ->check(CLI::IsMember({"error", "warn", "info", "debug"}));
  std::string scenario, out, sim_run_id;
  std::vector<std::string> overrides;

  CLI::App* sim = app.add_subcommand("sim", "run every agent in one process (the reference)");
  sim->add_option("scenario", scenario, "scenario YAML file")->required();
  sim->add_option("--out", out, "output directory (default runs/<scenario name>)");
  sim->add_option("--set", overrides, "override a scenario key: key.path=value (repeatable)");
  sim->add_option("--run-id", sim_run_id, "the run's id in summary.json (default: derived from the resolved scenario)");

  bool check_as_json = false, check_resolved = false;
  CLI::App* chk = app.add_subcommand("check", "validate a scenario and print its agents, links and graph");
  chk->add_option("scenario", scenario, "scenario YAML file")->required();
  chk->add_option("--set", overrides, "override a scenario key: key.path=value (repeatable)");
  CLI::Option* json_flag =
      chk->add_flag("--json", check_as_json, "print one JSON object (agents, links, graph facts) instead");
  chk->add_flag("--resolved", check_resolved,
                "print the scenario with every extends and --set applied, in canonical form, instead")
      ->excludes(json_flag);

  std::vector<std::string> report_dirs;
  CLI::App* rep = app.add_subcommand("report", "figures and index.html of a run; a second run overlays its errors");
  rep->add_option("dirs", report_dirs, "run directory, and optionally a second one to compare")
      ->required()
      ->expected(1, 2);

  // `sweep CAMPAIGN --out DIR`; `sweep --point RUN_ID DIR` runs one point of a plan (what the
  // executors start); `sweep --collect DIR` imports finished points (docs/campaigns.md).
  std::string sweep_target, sweep_point;
  bool sweep_collect = false;
  tasksync::campaign::SweepOptions sweep_options;
  CLI::App* swp = app.add_subcommand("sweep", "run a campaign of points into a results database (docs/campaigns.md)");
  swp->add_option("target", sweep_target, "campaign YAML file (with --point or --collect: the campaign directory)")
      ->required();
  swp->add_option("--out", sweep_options.out_dir, "campaign directory: plan.json, runs/, campaign.sqlite, results.csv");
  swp->add_option("--jobs", sweep_options.jobs, "points run at once (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  swp->add_flag("--retry-failed", sweep_options.retry_failed, "run the points recorded as failed again");
  swp->add_option("--executor", sweep_options.executor,
                  "local: child processes on this host; slurm: a Slurm job array (docs/campaigns.md#on-a-slurm-cluster)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, tasksync::campaign::Executor>{
          {"local", tasksync::campaign::Executor::kLocal}, {"slurm", tasksync::campaign::Executor::kSlurm}}));
  swp->add_option("--slurm-tasks", sweep_options.slurm.tasks, "array tasks (default: one per point, at most 1000)")
      ->check(CLI::PositiveNumber);
  swp->add_option("--slurm-args", sweep_options.slurm.sbatch_args,
                  "more sbatch options, split at spaces: \"--partition=short --time=1:00:00\"");
  swp->add_flag("--wait", sweep_options.slurm.wait, "with --executor slurm: wait for the job array, then collect");
  swp->add_option("--point", sweep_point, "run only this point of the directory's plan.json (executors use it)");
  swp->add_flag("--collect", sweep_collect, "import the directory's finished points into its database");

  CLI::App* swr = app.add_subcommand(
      "sweep-report", "figures and index.html of a campaign: DIR [--metric M]... [--x KEY] [--by KEY]... [--facet KEY]");
  swr->prefix_command();  // everything after it is the script's (docs/campaigns.md#figures)

  // The distributed pieces share these options.
  tasksync::ProcessOptions process;
  process.run_id.clear();
  std::string clock = "virtual";
  int timeout_s = 0;
  bool ros2_mirror = false;
  auto distributed = [&](CLI::App* cmd) {
    cmd->add_option("scenario", process.scenario_file, "scenario YAML file")->required();
    cmd->add_option("--set", process.overrides, "override a scenario key: key.path=value (repeatable)");
    cmd->add_option("--clock", clock, "virtual (deterministic) or realtime (1 kHz wall clock)")
        ->check(CLI::IsMember({"virtual", "realtime"}));
    cmd->add_option("--run-id", process.run_id, "topic prefix shared by one run's processes");
    cmd->add_option("--domain", process.domain, "DDS domain id (default 0)");
    cmd->add_option("--dds-config", process.dds_config,
                    "Cyclone DDS XML config file, or a deploy/cyclonedds name: loopback, lan-multicast, "
                    "lan-unicast, ... (default: TASKSYNC_DDS_CONFIG, else CYCLONEDDS_URI, else loopback)");
    cmd->add_option("--timeout", timeout_s, "seconds to wait for peers before failing (default 60, or 3 per agent when more)")
        ->check(CLI::PositiveNumber);
    cmd->add_flag("--ros2", ros2_mirror, "mirror every agent's outputs for ROS 2 (as --set ros2.mirror=true; docs/ros2.md)");
  };
  tasksync::LaunchOptions launch_options;
  CLI::App* run = app.add_subcommand("run", "N agent processes + coordinator on this host over DDS");
  distributed(run);
  run->add_option("--out", out, "output directory (default runs/<scenario name>)");
  run->add_option("--status-port", process.status_port,
                  "serve the coordinator's /status and /metrics on 127.0.0.1 at this port (0: any free port)");
  run->add_option("--agent-wrapper", launch_options.agent_wrapper,
                  "command prefix for each agent process, e.g. 'taskset -c 1'");
  std::string agent_priority = "idle";
  run->add_option("--agent-priority", agent_priority,
                  "idle (default): under the virtual clock the agents take only CPU time nothing else wants "
                  "(SCHED_IDLE), so the coordinator and a live page stay responsive; normal: as any process. "
                  "Real-time agents run SCHED_FIFO either way")
      ->check(CLI::IsMember({"idle", "normal"}));
  int agent_id = 0;
  CLI::App* agent = app.add_subcommand("agent", "one agent process (for LAN and containers)");
  distributed(agent);
  agent->add_option("--id", agent_id, "agent id in the scenario")->required();
  CLI::App* coordinator = app.add_subcommand("coordinator", "collects telemetry, writes the outputs");
  distributed(coordinator);
  coordinator->add_option("--out", out, "output directory")->required();
  coordinator->add_option("--status-port", process.status_port,
                          "serve /status and /metrics on 127.0.0.1 at this port (0: any free port)");

  // Introspection of a running group (docs/transport.md): DDS's discovery data and output topics.
  tasksync::IntrospectionOptions looking;
  double ps_wait_s = 2.0, echo_wait_s = 10.0;
  auto introspection = [&](CLI::App* cmd, double& wait_s, const char* wait_help) {
    cmd->add_option("--run-id", looking.run_id, "only this run (default: every run on the domain)");
    cmd->add_option("--domain", looking.process.domain, "DDS domain id (default 0)");
    cmd->add_option("--dds-config", looking.process.dds_config,
                    "Cyclone DDS XML config file or shipped name, as for run (default: loopback)");
    cmd->add_flag("--json", looking.json, "JSON instead of text");
    cmd->add_option("--wait", wait_s, wait_help)->check(CLI::PositiveNumber);
  };
  CLI::App* ps = app.add_subcommand("ps", "list the live agents and coordinators on the DDS domain");
  introspection(ps, ps_wait_s, "seconds to listen for participants and their steps (default 2)");
  int echo_agent = 0;
  long echo_count = 0;
  CLI::App* echo = app.add_subcommand("echo", "print one agent's r_i samples live, decoded");
  echo->add_option("agent", echo_agent, "agent id")->required();
  introspection(echo, echo_wait_s, "seconds to wait for the agent to be running (default 10)");
  echo->add_option("--count", echo_count, "stop after this many samples (default: until the agent is done)")
      ->check(CLI::PositiveNumber);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  // Every line on stderr names the process (docs/architecture.md#logs).
  const std::string process_name = *sim ? "sim" : *run ? "launcher" : *coordinator ? "coordinator"
                                   : *agent ? "agent[" + std::to_string(agent_id) + "]" : "tasksync";
  tasksync::log::configure(process_name, tasksync::log::parse_level(log_level));
  try {
    if (*sim) return simulate(scenario, overrides, out, sim_run_id);
    if (*chk) {
      return check(scenario, overrides,
                   check_resolved ? CheckOutput::kResolved : check_as_json ? CheckOutput::kJson : CheckOutput::kText);
    }
    if (*rep) return report(report_dirs);
    if (*swr) return sweep_report(swr->remaining());
    if (*swp) return sweep(sweep_target, sweep_point, sweep_collect, sweep_options);
    looking.wait = std::chrono::milliseconds(static_cast<long>((*ps ? ps_wait_s : echo_wait_s) * 1000));
    if (*ps) return tasksync::run_ps(looking);
    if (*echo) return tasksync::run_echo(looking, echo_agent, echo_count);
    if (ros2_mirror) process.overrides.push_back("ros2.mirror=true");
    process.clock = clock == "realtime" ? tasksync::Clock::kRealtime : tasksync::Clock::kVirtual;
    process.timeout = timeout_s > 0 ? std::chrono::seconds(timeout_s)
                                    : tasksync::default_timeout(
                                          tasksync::load_scenario(process.scenario_file, process.overrides).agents.size());
    if (*run) {
      launch_options.process = process;
      launch_options.idle_agents = agent_priority == "idle";
      launch_options.out_dir = out;
      return launch(launch_options);
    }
    if (process.run_id.empty()) process.run_id = "default";
    if (*agent) return tasksync::run_agent(process, agent_id);
    return tasksync::run_coordinator(process, out);
  } catch (const tasksync::ConfigError& e) {
    tasksync::log::error(e.what());
    return kExitBadInput;
  } catch (const tasksync::transport::SecurityError& e) {  // the material refuses: bad input too
    tasksync::log::error(e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    tasksync::log::error(e.what());
    return kExitFailed;
  }
}
