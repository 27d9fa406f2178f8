#include "tasksync/campaign/sweep.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <thread>

#include "tasksync/campaign/database.hpp"
#include "tasksync/campaign/plan.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/config_node.hpp"

extern char** environ;

namespace tasksync::campaign {

namespace {

/// Set by SIGINT/SIGTERM: launch nothing more, let the running points finish (a second signal
/// kills them). The handler only counts; the loop acts on it.
volatile sig_atomic_t g_stop_requests = 0;
void request_stop(int) { g_stop_requests = g_stop_requests + 1; }

using Clock = std::chrono::steady_clock;

/// One child: `tasksync sweep --point RUN_ID DIR`, in its own process group (a terminal's Ctrl-C
/// reaches only the sweep, which decides), its output in the point's point.log.
pid_t spawn_point(const std::string& self_exe, const std::filesystem::path& dir, const Point& p) {
  std::filesystem::create_directories(run_dir(dir, p.run_id));
  const std::string log = (run_dir(dir, p.run_id) / "point.log").string();
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attr, 0);
  std::vector<std::string> argv{self_exe, "sweep", "--point", p.run_id, dir.string()};
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, self_exe.c_str(), &files, &attr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attr);
  if (rc != 0) throw std::runtime_error("cannot start " + self_exe + ": " + std::strerror(rc));
  return pid;
}

std::optional<nlohmann::json> read_point(const std::filesystem::path& dir, const std::string& run_id) {
  std::ifstream in(point_file(dir, run_id));
  if (!in) return std::nullopt;
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;  // never half-written (renamed into place); foreign junk counts as missing
  }
}

std::string describe(const Point& p) {
  std::string out;
  for (const auto& [key, value] : p.varied) out += " " + key + "=" + (value.empty() ? "-" : value);
  return out + " repeat=" + std::to_string(p.repeat);
}

std::string duration_text(double seconds) {
  char buffer[32];
  const long s = std::lround(seconds);
  if (s >= 3600) std::snprintf(buffer, sizeof buffer, "%ldh%02ldm", s / 3600, s / 60 % 60);
  else std::snprintf(buffer, sizeof buffer, "%ldm%02lds", s / 60, s % 60);
  return buffer;
}

/// done/total, failures and ETA: one updating line on a terminal, else a line per point.
class Progress {
 public:
  Progress(int total, int already_done) : total_(total), done_(already_done), live_(isatty(STDERR_FILENO)) {}

  void finished(const Point& p, const nlohmann::json& result) {
    ++done_;
    ++run_;
    const bool ok = result.value("status", "") == "ok";
    failed_ += ok ? 0 : 1;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    const double eta = elapsed / run_ * (total_ - done_);
    if (live_) {
      std::fprintf(stderr, "\r  %d/%d done, %d failed, ETA %s   ", done_, total_, failed_, duration_text(eta).c_str());
      if (!ok) std::fprintf(stderr, "\n  failed %s:%s: %s\n", p.run_id.c_str(), describe(p).c_str(),
                            result.value("error", nlohmann::json("?")).dump().c_str());
    } else {
      std::printf("[%d/%d] %s %s %.2f s%s%s\n", done_, total_, p.run_id.c_str(), ok ? "ok" : "failed",
                  result.value("wall_seconds", 0.0), describe(p).c_str(),
                  ok ? "" : (": " + result.value("error", nlohmann::json("?")).dump()).c_str());
      std::fflush(stdout);
    }
  }
  void end() const {
    if (live_) std::fprintf(stderr, "\n");
  }
  int failed() const { return failed_; }

 private:
  int total_, done_, run_ = 0, failed_ = 0;
  bool live_;
  Clock::time_point start_ = Clock::now();
};

/// The points of the plan with a point.json, and the rows of those without.
void import_existing(const std::filesystem::path& dir, const Plan& plan, CampaignDatabase& db) {
  std::vector<std::pair<const Point*, nlohmann::json>> finished;
  std::vector<std::string> gone;
  const std::map<std::string, std::string> rows = db.statuses();
  for (const Point& p : plan.points) {
    if (auto result = read_point(dir, p.run_id)) finished.emplace_back(&p, std::move(*result));
    else if (rows.count(p.run_id)) gone.push_back(p.run_id);
  }
  db.import(finished, gone);
}

struct SignalGuard {
  SignalGuard() {
    struct sigaction action {};
    action.sa_handler = request_stop;  // no SA_RESTART: waitpid returns EINTR and the loop looks
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, &old_int);
    sigaction(SIGTERM, &action, &old_term);
    g_stop_requests = 0;
  }
  ~SignalGuard() {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  }
  struct sigaction old_int {}, old_term {};
};

/// Runs `todo` J at a time; imports each as it finishes. @return points that ended without a
/// point.json (crashed or killed children).
int execute_local(const std::filesystem::path& dir, const std::vector<const Point*>& todo,
                  int jobs, const std::string& self_exe, CampaignDatabase& db, Progress& progress) {
  const SignalGuard guard;
  std::map<pid_t, const Point*> running;
  size_t next = 0;
  int lost = 0;
  bool killed = false;
  while (next < todo.size() || !running.empty()) {
    while (g_stop_requests == 0 && next < todo.size() && static_cast<int>(running.size()) < jobs) {
      const Point* p = todo[next++];
      running.emplace(spawn_point(self_exe, dir, *p), p);
    }
    if (g_stop_requests > 1 && !killed) {
      for (const auto& [pid, p] : running) kill(-pid, SIGTERM);
      killed = true;
    }
    if (running.empty()) break;
    int raw = 0;
    const pid_t pid = waitpid(-1, &raw, 0);
    if (pid < 0) continue;  // EINTR: a signal; look at the requests again
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    const Point* p = it->second;
    running.erase(it);
    if (auto result = read_point(dir, p->run_id)) {
      db.import({{p, *result}});
      progress.finished(*p, *result);
    } else {
      ++lost;
      log::warn(log::format("point %s ended (%s %d) without %s; it runs again next time", p->run_id.c_str(),
                            WIFEXITED(raw) ? "status" : "signal", WIFEXITED(raw) ? WEXITSTATUS(raw) : WTERMSIG(raw),
                            point_file(dir, p->run_id).c_str()));
    }
  }
  return lost;
}

}  // namespace

int run_sweep(const SweepOptions& options) {
  // Every refusal (exit 2) comes before the first write: a refused sweep leaves DIR as it was,
  // or absent. The database, opened last, refuses only a file that was there, unchanged.
  const Campaign campaign = load_campaign(options.campaign_file);
  const std::filesystem::path& dir = options.out_dir;
  Plan plan = make_plan(campaign, {});
  if (std::filesystem::exists(plan_file(dir))) {
    const Plan earlier = read_plan(dir);
    check_same_campaign(plan_file(dir), earlier.campaign_file, earlier.campaign_sha256, plan);
  }
  const bool slurm = options.executor == Executor::kSlurm;
  if (slurm) find_sbatch();
  plan.points = expand_points(campaign);
  std::filesystem::create_directories(dir);
  CampaignDatabase db(dir / "campaign.sqlite", plan);
  write_plan(dir, plan);
  import_existing(dir, plan, db);

  const std::map<std::string, std::string> rows = db.statuses();
  std::vector<const Point*> todo;
  int recorded = 0, recorded_failed = 0;
  for (const Point& p : plan.points) {
    const auto row = rows.find(p.run_id);
    if (row != rows.end()) {
      ++recorded;
      recorded_failed += row->second == "ok" ? 0 : 1;
    }
    if (row == rows.end() || (row->second != "ok" && options.retry_failed)) todo.push_back(&p);
  }
  const int jobs = options.jobs > 0 ? options.jobs : std::max(1u, std::thread::hardware_concurrency());
  std::printf("campaign %s: %zu points, %d recorded (%d failed), %zu to run (%s) into %s\n", campaign.file.c_str(),
              plan.points.size(), recorded, recorded_failed, todo.size(),
              slurm ? "as a Slurm job array" : (std::to_string(jobs) + " at a time").c_str(), dir.c_str());
  std::fflush(stdout);
  int lost = 0;
  if (slurm && !todo.empty()) {
    // The array tasks write their point.json files into DIR; imported once the job has ended.
    const std::string job = submit_slurm(dir, todo, options.slurm, options.self_exe);
    if (!options.slurm.wait) {
      std::printf("when job %s has ended: tasksync sweep --collect %s\n", job.c_str(), dir.c_str());
      return 0;
    }
    import_existing(dir, plan, db);
  } else if (!slurm) {
    Progress progress(static_cast<int>(plan.points.size()), static_cast<int>(plan.points.size() - todo.size()));
    lost = execute_local(dir, todo, jobs, options.self_exe, db, progress);
    progress.end();
  }
  db.export_csv(dir / "results.csv");

  int ok = 0, failed = 0;
  const std::map<std::string, std::string> final_rows = db.statuses();
  for (const Point& p : plan.points) {
    const auto row = final_rows.find(p.run_id);
    if (row != final_rows.end()) (row->second == "ok" ? ok : failed) += 1;
  }
  const int missing = static_cast<int>(plan.points.size()) - ok - failed;
  std::printf("campaign %s: %d ok, %d failed, %d not run; %s\n", campaign.file.c_str(), ok, failed, missing,
              (dir / "results.csv").c_str());
  return g_stop_requests > 0 || lost > 0 || missing > 0 ? 1 : 0;
}

int collect(const std::filesystem::path& dir) {
  const Plan plan = read_plan(dir);
  const std::filesystem::path file = dir / "campaign.sqlite";
  std::unique_ptr<CampaignDatabase> db;
  try {
    db = std::make_unique<CampaignDatabase>(file, plan);
  } catch (const DamagedDatabase& e) {
    // Kept for a look, with its journal should it have one; the new file is built from point.json.
    const std::filesystem::path damaged = file.string() + ".damaged";
    std::filesystem::rename(file, damaged);
    const std::filesystem::path journal = file.string() + "-journal";
    if (std::filesystem::exists(journal)) std::filesystem::rename(journal, damaged.string() + "-journal");
    log::warn(file.string() + ": damaged: " + e.reason() + "; kept as " + damaged.string() +
              ", rebuilt from the point.json files of " + plan_file(dir).string());
    db = std::make_unique<CampaignDatabase>(file, plan);
  }
  import_existing(dir, plan, *db);
  db->export_csv(dir / "results.csv");
  return static_cast<int>(db->statuses().size());
}

}  // namespace tasksync::campaign
