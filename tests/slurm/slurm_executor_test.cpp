// The Slurm executor without a cluster: the job script run by bash as array tasks would run it
// (with a stand-in for tasksync), and submit_slurm against stand-ins for sbatch. The real
// cluster: ctest -L slurm (tests/slurm/campaign_test.py).
#include "tasksync/campaign/slurm_executor.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "runtime/run_helpers.hpp"
#include "tasksync/scenario/config_node.hpp"

namespace tasksync::campaign {
namespace {

using test::TempDir;

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string write_executable(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file) << text;
  std::filesystem::permissions(file, std::filesystem::perms::owner_all);
  return file.string();
}

/// PATH for the scope of one test.
class PathOverride {
 public:
  explicit PathOverride(const std::string& path) : old_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    setenv("PATH", path.c_str(), 1);
  }
  ~PathOverride() { setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

std::vector<Point> points(int n) {
  std::vector<Point> out(n);
  for (int i = 0; i < n; ++i) out[i].run_id = "run" + std::to_string(i);
  return out;
}

std::vector<const Point*> pointers(const std::vector<Point>& ps) {
  std::vector<const Point*> out;
  for (const Point& p : ps) out.push_back(&p);
  return out;
}

/// Runs the script as array task `task` would; @return bash's exit status.
int run_task(const std::filesystem::path& script, int task) {
  setenv("SWEEP_SCRIPT", script.c_str(), 1);
  const int raw = std::system(("SLURM_ARRAY_TASK_ID=" + std::to_string(task) + " bash \"$SWEEP_SCRIPT\"").c_str());
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(SlurmExecutor, ArrayTasksRunTheirStrideOfPointsWithPathsHoldingSpacesAndQuotes) {
  const TempDir tmp;
  const std::filesystem::path dir = tmp.path() / "camp 'a' $HOME";
  std::filesystem::create_directories(dir / "slurm");
  // The stand-in records each call (its arguments, one per line) in the task's own file.
  const std::string fake = write_executable(tmp.path() / "fake tasksync",
                                            "#!/bin/bash\nprintf '%s\\n' \"$@\" >>\"$4/calls-$SLURM_ARRAY_TASK_ID\"\n"
                                            "[ \"$3\" != run6 ] || exit 3\n");
  std::vector<std::string> ids;
  for (int i = 0; i < 8; ++i) ids.push_back("run" + std::to_string(i));
  const std::string script = sbatch_script(dir, ids, 3, fake);
  EXPECT_NE(script.find("#SBATCH --array=0-2\n"), std::string::npos) << script;
  EXPECT_NE(script.find("#SBATCH --output=\"" + (dir / "slurm").string() + "/task-%A_%a.out\""), std::string::npos);
  const std::filesystem::path file = dir / "slurm" / "sweep.sbatch";
  std::ofstream(file) << script;

  for (int task = 0; task < 3; ++task) {
    // Task 0 holds run6, whose stand-in fails: the task goes on and exits 1.
    EXPECT_EQ(run_task(file, task), task == 0 ? 1 : 0) << "task " << task;
    std::string expected;
    for (size_t i = task; i < ids.size(); i += 3) expected += "sweep\n--point\n" + ids[i] + "\n" + dir.string() + "\n";
    EXPECT_EQ(read_text(dir / ("calls-" + std::to_string(task))), expected) << "task " << task;
  }
  for (const std::string& id : ids) EXPECT_TRUE(std::filesystem::is_directory(dir / "runs" / id)) << id;
}

TEST(SlurmExecutor, SubmitsTheScriptWithTheOptionsAndReturnsTheJobId) {
  const TempDir tmp;
  write_executable(tmp.path() / "sbatch",
                   "#!/bin/sh\nprintf '%s\\n' \"$@\" >\"$(dirname \"$0\")/args\"\necho '4242;cluster'\n");
  const PathOverride path(tmp.path().string() + ":/usr/bin:/bin");
  const std::vector<Point> ps = points(5);
  SlurmOptions options;
  options.tasks = 2;
  options.wait = true;
  options.sbatch_args = " --partition=short  --time=00:10:00 ";
  EXPECT_EQ(submit_slurm(tmp.path() / "dir", pointers(ps), options, "/opt/tasksync"), "4242");
  const std::filesystem::path script = tmp.path() / "dir" / "slurm" / "sweep.sbatch";
  EXPECT_EQ(read_text(tmp.path() / "args"),
            "--parsable\n--wait\n--partition=short\n--time=00:10:00\n" + script.string() + "\n");
  EXPECT_EQ(read_text(script), sbatch_script(tmp.path() / "dir", {"run0", "run1", "run2", "run3", "run4"}, 2,
                                             "/opt/tasksync"));
  // More tasks than points: one per point.
  options.tasks = 9;
  submit_slurm(tmp.path() / "dir", pointers(ps), options, "/opt/tasksync");
  EXPECT_NE(read_text(script).find("#SBATCH --array=0-4\n"), std::string::npos);
}

TEST(SlurmExecutor, RefusedJobReportsSbatchsError) {
  const TempDir tmp;
  write_executable(tmp.path() / "sbatch",
                   "#!/bin/sh\necho 'sbatch: error: invalid partition specified: nope' >&2\nexit 1\n");
  const PathOverride path(tmp.path().string());
  const std::vector<Point> ps = points(1);
  try {
    submit_slurm(tmp.path(), pointers(ps), {}, "/opt/tasksync");
    FAIL() << "expected an error";
  } catch (const ConfigError&) {
    FAIL() << "a refused job is not a bad command line";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("(exit 1): sbatch: error: invalid partition specified: nope"),
              std::string::npos)
        << e.what();
  }
}

TEST(SlurmExecutor, NoSbatchOnPathIsABadCommandLineNamingIt) {
  const TempDir tmp;
  const PathOverride path(tmp.path().string());
  const std::vector<Point> ps = points(1);
  try {
    submit_slurm(tmp.path(), pointers(ps), {}, "/opt/tasksync");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("sbatch not found on PATH"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(tmp.path() / "slurm" / "sweep.sbatch"));
}

}  // namespace
}  // namespace tasksync::campaign
