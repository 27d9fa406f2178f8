// `tasksync report` and `tasksync sweep-report`: the figures, by the matplotlib scripts shipped in
// agent/report.

#include <spawn.h>
#include <sys/wait.h>

#include <CLI/CLI.hpp>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "command.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/config_node.hpp"

extern char** environ;

namespace tasksync::cli {
namespace {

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
    log::error("needs matplotlib for " + python + ": apt-get install python3-matplotlib");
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
      throw ConfigError(dir + ": expected a run directory with summary.json and timeseries.csv");
    }
  }
  const char* script_env = std::getenv("TASKSYNC_REPORT_SCRIPT");
  return run_report_script(script_env ? script_env : report_script("tasksync_report.py"), dirs);
}

/// The options of `tasksync sweep-report`: those of agent/report/tasksync_sweep_report.py.
struct SweepReportOptions {
  std::string dir, x, facet;
  std::vector<std::string> metrics, by;
};

/// `tasksync sweep-report DIR [options]`: a campaign's figures (agent/report/tasksync_sweep_report.py).
int sweep_report(const SweepReportOptions& o) {
  for (const char* file : {"campaign.sqlite", "plan.json"}) {  // the script reads both
    if (!std::filesystem::exists(std::filesystem::path(o.dir) / file)) {
      throw ConfigError(o.dir + ": expected a campaign directory with campaign.sqlite and plan.json");
    }
  }
  std::vector<std::string> args{o.dir};
  for (const std::string& m : o.metrics) args.insert(args.end(), {"--metric", m});
  if (!o.x.empty()) args.insert(args.end(), {"--x", o.x});
  for (const std::string& b : o.by) args.insert(args.end(), {"--by", b});
  if (!o.facet.empty()) args.insert(args.end(), {"--facet", o.facet});
  const char* script_env = std::getenv("TASKSYNC_SWEEP_REPORT_SCRIPT");
  return run_report_script(script_env ? script_env : report_script("tasksync_sweep_report.py"), args);
}

}  // namespace

void add_report_command(CLI::App& app, Commands& commands) {
  const auto dirs = std::make_shared<std::vector<std::string>>();
  CLI::App* rep = app.add_subcommand("report", "figures and index.html of a run; a second run overlays its errors");
  rep->add_option("dirs", *dirs, "run directory, and optionally a second one to compare")->required()->expected(1, 2);
  commands.push_back({rep, [dirs] { return report(*dirs); }});
}

void add_sweep_report_command(CLI::App& app, Commands& commands) {
  CLI::App* swr = app.add_subcommand(
      "sweep-report", "figures and index.html of a campaign: DIR [--metric M]... [--x KEY] [--by KEY]... [--facet KEY]");
  // Declared here, not left to the script, so they may come before or after DIR (docs/campaigns.md#figures).
  const auto o = std::make_shared<SweepReportOptions>();
  swr->add_option("dir", o->dir, "campaign directory (campaign.sqlite, plan.json)")->required();
  // One value each: `--metric M DIR` leaves DIR the positional.
  swr->add_option("--metric", o->metrics, "metric column (repeatable; default all)")->allow_extra_args(false);
  swr->add_option("--x", o->x, "varied key on the x axis (default: the first that varies)");
  swr->add_option("--by", o->by, "varied key with one line per value (repeatable; default: the rest)")
      ->allow_extra_args(false);
  swr->add_option("--facet", o->facet, "varied key with one panel per value (default none)");
  commands.push_back({swr, [o] { return sweep_report(*o); }});
}

}  // namespace tasksync::cli
