#include "tasksync/distributed/launcher.hpp"

#include <fcntl.h>
#include <sched.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <thread>

#include "tasksync/distributed/introspection.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {
namespace {

struct Child {
  std::string name;
  pid_t pid = -1;
  int status = -1;  ///< exit status once reaped; 128 + signal if killed
  bool done = false;
};

/// How long children get to leave by themselves before they are made to.
constexpr std::chrono::milliseconds kGrace{5000};

volatile sig_atomic_t g_signal = 0;
void on_signal(int sig) { g_signal = sig; }

std::string self_path() {
  char path[4096];
  const ssize_t n = readlink("/proc/self/exe", path, sizeof path - 1);
  if (n <= 0) throw std::runtime_error("cannot find the tasksync binary (/proc/self/exe)");
  path[n] = '\0';
  return path;
}

/// Starts argv as a child that the kernel sends SIGTERM when this launcher dies, however it dies
/// (PR_SET_PDEATHSIG, kept across exec), so a SIGKILLed launcher leaves nothing running. The
/// child joins process group `group` (0: a new one, led by it), which the launcher signals as a
/// whole: so what a child starts (a wrapper's own children) is signalled too, and a terminal's
/// Ctrl-C reaches the launcher alone, which passes it on once. `idle`: the child runs
/// SCHED_IDLE, which its exec and every thread it starts keep.
pid_t spawn(const std::vector<std::string>& argv, pid_t group, bool idle = false) {
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  int exec_error[2];  // the child's errno when exec fails; closed by a successful exec
  if (pipe2(exec_error, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe2: ") + std::strerror(errno));
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("cannot start " + argv[0] + ": fork: " + std::strerror(errno));
  if (pid == 0) {
    // Only async-signal-safe calls until exec. A launcher gone before the prctl took effect would
    // never send the signal: then leave at once.
    if (prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || getppid() != parent || setpgid(0, group) != 0) _exit(127);
    const sched_param no_priority{};
    // A plain system call, as the others here; a lower class is always granted.
    if (idle && sched_setscheduler(0, SCHED_IDLE, &no_priority) != 0) _exit(127);
    execvp(args[0], args.data());
    const int error = errno;
    (void)!write(exec_error[1], &error, sizeof error);
    _exit(127);
  }
  close(exec_error[1]);
  setpgid(pid, group == 0 ? pid : group);  // as the child does: whichever runs first, no signal misses it
  int error = 0;
  const ssize_t got = read(exec_error[0], &error, sizeof error);
  close(exec_error[0]);
  if (got == static_cast<ssize_t>(sizeof error)) {
    waitpid(pid, nullptr, 0);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(error));
  }
  return pid;
}

std::vector<std::string> common_args(const ProcessOptions& o) {
  std::vector<std::string> args{o.scenario_file, "--run-id", o.run_id, "--clock", to_string(o.clock),
                                "--domain", std::to_string(o.domain), "--timeout",
                                std::to_string(o.timeout.count()), "--log-level", log::to_string(log::level())};
  if (!o.dds_config.empty()) args.insert(args.end(), {"--dds-config", o.dds_config});
  for (const std::string& s : o.overrides) args.insert(args.end(), {"--set", s});
  return args;
}

/// Reaps every child that has exited; returns true if one did.
bool reap(std::vector<Child>& children) {
  bool any = false;
  for (Child& c : children) {
    if (c.done) continue;
    int raw = 0;
    if (waitpid(c.pid, &raw, WNOHANG) == c.pid) {
      c.done = true;
      c.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
      any = true;
    }
  }
  return any;
}

/// Signals the children's process group, led by the first (the coordinator; the group outlives
/// its leader), while a child runs: a group with no member left may have its number reused.
void signal_all(const std::vector<Child>& children, int sig) {
  if (std::any_of(children.begin(), children.end(), [](const Child& c) { return !c.done; })) {
    kill(-children.front().pid, sig);
  }
}

/// Reaps children for up to `grace`; true once none is left running.
bool wait_for_exit(std::vector<Child>& children, std::chrono::milliseconds grace) {
  const auto until = std::chrono::steady_clock::now() + grace;
  for (;;) {
    reap(children);
    bool running = false;
    for (const Child& c : children) running = running || !c.done;
    if (!running) return true;
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
}

/// SIGTERM to every child still running, SIGKILL after a grace period: nobody is left behind.
void stop_all(std::vector<Child>& children) {
  signal_all(children, SIGTERM);
  if (wait_for_exit(children, kGrace)) return;
  signal_all(children, SIGKILL);
  for (Child& c : children) {
    if (!c.done) {
      waitpid(c.pid, nullptr, 0);
      c.done = true;
      c.status = 128 + SIGKILL;
    }
  }
}

/// The soft limit of open files up to the hard one, for this launcher and (inherited) every
/// child: a Cyclone participant holds a few sockets and a pipe each, the coordinator one
/// telemetry stream per agent, and the 1024 some systems set as the soft limit is near.
void raise_open_file_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = limit.rlim_max;
    setrlimit(RLIMIT_NOFILE, &limit);
  }
}

}  // namespace

int run_launcher(const Scenario& scenario, const LaunchOptions& o) {
  check_security_material(scenario);  // a bad file stops the run before any process starts (exit 2)
  // Every process of the run takes a participant index on this host (exit 2 if too few).
  check_participant_indices(o.process, static_cast<int>(scenario.agents.size()) + 1);
  // A second run with a live run's id would join its topics: its agents as restarted ones.
  if (!o.fresh_run_id) refuse_live_run_id(o.process);
  raise_open_file_limit();
  const std::string self = self_path();

  struct sigaction action {};
  action.sa_handler = on_signal;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  std::vector<Child> children;
  const bool idle_agents = o.idle_agents && o.process.clock == Clock::kVirtual;
  std::vector<std::string> wrapper;
  std::istringstream words(o.agent_wrapper);
  for (std::string w; words >> w;) wrapper.push_back(w);
  try {
    std::vector<std::string> argv{self, "coordinator"};
    for (const std::string& a : common_args(o.process)) argv.push_back(a);
    argv.insert(argv.end(), {"--out", o.out_dir.string(), "--run-id-checked"});
    if (o.process.status_port >= 0) argv.insert(argv.end(), {"--status-port", std::to_string(o.process.status_port)});
    children.push_back({"coordinator", spawn(argv, 0)});
    for (const AgentSpec& agent : scenario.agents) {
      std::vector<std::string> args = wrapper;
      args.insert(args.end(), {self, "agent"});
      for (const std::string& a : common_args(o.process)) args.push_back(a);
      args.insert(args.end(), {"--id", std::to_string(agent.id)});
      children.push_back({"agent " + std::to_string(agent.id), spawn(args, children.front().pid, idle_agents)});
    }
  } catch (const std::exception& e) {
    log::error(e.what());
    stop_all(children);
    return 1;
  }

  // Supervise: the run ends when the coordinator does; an agent that fails ends it early.
  std::string failed_part;
  while (!children[0].done) {
    if (g_signal) {
      signal_all(children, g_signal);  // children shut down cleanly; the coordinator writes a summary
      if (failed_part.empty()) failed_part = std::string("interrupted by ") + strsignal(g_signal);
      g_signal = 0;
    }
    reap(children);
    for (const Child& c : children) {
      if (c.done && c.status != 0 && failed_part.empty() && &c != &children[0]) {
        failed_part = c.name + " exited with status " + std::to_string(c.status);
        signal_all(children, SIGTERM);
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  // Agents leave after the coordinator's STOP; give them a moment, then make sure.
  wait_for_exit(children, kGrace);
  stop_all(children);
  for (const Child& c : children) {
    if (c.status != 0 && failed_part.empty()) failed_part = c.name + " exited with status " + std::to_string(c.status);
  }
  if (!failed_part.empty()) {
    log::error("failed: " + failed_part);
    // The coordinator refused its input (it says which): so does the run.
    return children.front().status == 2 ? 2 : 1;
  }
  return 0;
}

}  // namespace tasksync
