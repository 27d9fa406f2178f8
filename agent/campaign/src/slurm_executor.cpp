#include "tasksync/campaign/slurm_executor.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "tasksync/campaign/plan.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/config_node.hpp"

extern char** environ;

namespace tasksync::campaign {

namespace {

/// `name` as the shell finds it on PATH, or "" when it is not there.
std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path ? path : "");
  for (std::string d; std::getline(dirs, d, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(d.empty() ? "." : d) / name;
    if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

/// One word for bash, whatever it holds: single quotes, each ' as '\''.
std::string shell_quote(const std::string& word) {
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

std::string sbatch_script(const std::filesystem::path& dir, const std::vector<std::string>& run_ids, int tasks,
                          const std::string& self_exe) {
  const std::string slurm_dir = (dir / "slurm").string();
  std::ostringstream s;
  s << "#!/bin/bash\n"
       "# Written by `tasksync sweep --executor slurm` (docs/campaigns.md#on-a-slurm-cluster): "
    << run_ids.size() << " points of\n# " << dir.string() << "/plan.json in " << tasks
    << " array tasks; task t runs the points t, t + " << tasks
    << ", ... one after another.\n"
       "# Each writes runs/RUN_ID/ and last runs/RUN_ID/point.json; then: tasksync sweep --collect DIR\n"
       "#SBATCH --job-name=tasksync-sweep\n"
    << "#SBATCH --array=0-" << tasks - 1 << "\n"
    << "#SBATCH --output=\"" << slurm_dir << "/task-%A_%a.out\"\n"
    << "#SBATCH --error=\"" << slurm_dir << "/task-%A_%a.err\"\n"
    << "set -u\n"
    << "tasksync=" << shell_quote(self_exe) << "\n"
    << "dir=" << shell_quote(dir.string()) << "\n"
    << "tasks=" << tasks << "\n"
    << "points=(\n";
  for (const std::string& id : run_ids) s << "  " << id << "\n";
  s << ")\n"
       "status=0\n"
       "for ((i = SLURM_ARRAY_TASK_ID; i < ${#points[@]}; i += tasks)); do\n"
       "  run_id=${points[i]}\n"
       "  mkdir -p \"$dir/runs/$run_id\"\n"
       "  echo \"point $run_id on $(hostname)\"\n"
       "  # A failed point is recorded in its point.json with exit 0; anything else is a crash.\n"
       "  \"$tasksync\" sweep --point \"$run_id\" \"$dir\" >\"$dir/runs/$run_id/point.log\" 2>&1 ||\n"
       "    { echo \"point $run_id: tasksync exited with status $? (runs/$run_id/point.log)\" >&2; status=1; }\n"
       "done\n"
       "exit \"$status\"\n";
  return s.str();
}

std::string find_sbatch() {
  const std::string sbatch = find_on_path("sbatch");
  if (sbatch.empty()) {
    throw ConfigError("--executor slurm: sbatch not found on PATH: expected Slurm's client commands "
                      "(run on a login node of the cluster; Debian: slurm-client)");
  }
  return sbatch;
}

std::string submit_slurm(const std::filesystem::path& dir, const std::vector<const Point*>& todo,
                         const SlurmOptions& options, const std::string& self_exe) {
  const std::string sbatch = find_sbatch();
  const std::filesystem::path shared = std::filesystem::absolute(dir).lexically_normal();
  const int limit = options.tasks > 0 ? options.tasks : kMaxArrayTasks;
  const int tasks = std::min(limit, static_cast<int>(todo.size()));
  std::vector<std::string> run_ids;
  for (const Point* p : todo) run_ids.push_back(p->run_id);
  const std::filesystem::path slurm_dir = shared / "slurm";
  std::filesystem::create_directories(slurm_dir);
  const std::filesystem::path script = slurm_dir / "sweep.sbatch";
  write_atomically(script, sbatch_script(shared, run_ids, tasks, self_exe));

  std::vector<std::string> argv{sbatch, "--parsable"};
  if (options.wait) argv.push_back("--wait");
  std::istringstream extra(options.sbatch_args);
  argv.insert(argv.end(), std::istream_iterator<std::string>(extra), std::istream_iterator<std::string>());
  argv.push_back(script.string());
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);

  // stdout (the job id, printed at submission, also with --wait) through a pipe; stderr kept
  // in a file to quote when sbatch refuses the job.
  const std::string errors = (slurm_dir / "sbatch.err").string();
  int out[2];
  if (pipe(out) != 0) throw std::runtime_error(std::string("sbatch: pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&files, out[0]);
  posix_spawn_file_actions_addclose(&files, out[1]);
  posix_spawn_file_actions_addopen(&files, STDERR_FILENO, errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, sbatch.c_str(), &files, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  close(out[1]);
  if (rc != 0) {
    close(out[0]);
    throw std::runtime_error("cannot start " + sbatch + ": " + std::strerror(rc));
  }
  FILE* job_line = fdopen(out[0], "r");
  char buffer[256] = {};
  std::string job_id;
  if (std::fgets(buffer, sizeof buffer, job_line)) {
    job_id = buffer;
    job_id = job_id.substr(0, job_id.find_first_of(";\n"));  // --parsable: "ID" or "ID;CLUSTER"
    std::printf("submitted Slurm job %s: %d array tasks for %zu points (%s)\n", job_id.c_str(), tasks,
                todo.size(), script.c_str());
    if (options.wait) std::printf("waiting for job %s to end\n", job_id.c_str());
    std::fflush(stdout);
  }
  while (std::fgets(buffer, sizeof buffer, job_line)) {
  }
  std::fclose(job_line);
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
  if (job_id.empty()) {
    throw std::runtime_error("sbatch " + script.string() + " failed (exit " + std::to_string(status) +
                             "): " + read_file(errors));
  }
  // With --wait, sbatch's status is the highest of the array tasks': a point that crashed.
  if (status != 0) {
    log::warn(log::format("Slurm job %s ended with status %d: see %s/task-%s_*.err", job_id.c_str(), status,
                          slurm_dir.c_str(), job_id.c_str()));
  }
  return job_id;
}

}  // namespace tasksync::campaign
