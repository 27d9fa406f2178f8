// `tasksync sweep`: a campaign of points into a results database (docs/campaigns.md).

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

#include "command.hpp"
#include "positive.hpp"
#include "tasksync/campaign/plan.hpp"
#include "tasksync/campaign/sweep.hpp"
#include "tasksync/scenario/config_node.hpp"

namespace tasksync::cli {
namespace {

/// The path of this binary, for the child processes a sweep starts.
std::string self_exe() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this binary (/proc/self/exe): " + error.message());
  return self.string();
}

int sweep(const std::string& target, const std::string& point, bool collect,
          campaign::SweepOptions options) {
  if (!point.empty() && collect) throw ConfigError("sweep: expected --point or --collect, not both");
  if (!point.empty()) {
    campaign::run_point(target, point, self_exe());
    return 0;
  }
  if (collect) {
    std::printf("%s: %d points recorded\n", target.c_str(), campaign::collect(target));
    return 0;
  }
  if (options.out_dir.empty()) throw ConfigError("sweep " + target + ": expected --out DIR");
  const bool slurm_options = options.slurm.tasks > 0 || !options.slurm.sbatch_args.empty() || options.slurm.wait;
  if (slurm_options && options.executor != campaign::Executor::kSlurm) {
    throw ConfigError("sweep: --slurm-tasks, --slurm-args and --wait need --executor slurm");
  }
  options.campaign_file = target;
  options.self_exe = self_exe();
  return campaign::run_sweep(options);
}

}  // namespace

void add_sweep_command(CLI::App& app, Commands& commands) {
  struct Options {
    std::string target, point;
    bool collect = false;
    campaign::SweepOptions sweep;
  };
  const auto o = std::make_shared<Options>();
  // `sweep CAMPAIGN --out DIR`; `sweep --point RUN_ID DIR` runs one point of a plan (what the
  // executors start); `sweep --collect DIR` imports finished points (docs/campaigns.md).
  CLI::App* swp = app.add_subcommand("sweep", "run a campaign of points into a results database (docs/campaigns.md)");
  swp->add_option("target", o->target, "campaign YAML file (with --point or --collect: the campaign directory)")
      ->required();
  swp->add_option("--out", o->sweep.out_dir, "campaign directory: plan.json, runs/, campaign.sqlite, results.csv");
  swp->add_option("--jobs", o->sweep.jobs, "points run at once (default: the number of cores)")
      ->check(kPositive);
  swp->add_flag("--retry-failed", o->sweep.retry_failed, "run the points recorded as failed again");
  swp->add_option("--executor", o->sweep.executor,
                  "local: child processes on this host; slurm: a Slurm job array (docs/campaigns.md#on-a-slurm-cluster)")
      ->transform(CLI::CheckedTransformer(std::map<std::string, campaign::Executor>{
          {"local", campaign::Executor::kLocal}, {"slurm", campaign::Executor::kSlurm}}));
  swp->add_option("--slurm-tasks", o->sweep.slurm.tasks, "array tasks (default: one per point, at most 1000)")
      ->check(kPositive);
  swp->add_option("--slurm-args", o->sweep.slurm.sbatch_args,
                  "more sbatch options, split at spaces: \"--partition=short --time=1:00:00\"");
  swp->add_flag("--wait", o->sweep.slurm.wait, "with --executor slurm: wait for the job array, then collect");
  swp->add_option("--point", o->point, "run only this point of the directory's plan.json (executors use it)");
  swp->add_flag("--collect", o->collect, "import the directory's finished points into its database");
  commands.push_back({swp, [o] { return sweep(o->target, o->point, o->collect, o->sweep); }});
}

}  // namespace tasksync::cli
