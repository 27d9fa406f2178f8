// The tasksync binary as a user runs it: exit status 0 / 1 / 2 and messages naming the problem.

#include <gtest/gtest.h>

#include <fstream>

#include "runtime/run_helpers.hpp"

namespace tasksync {
namespace {

using test::run_tasksync;
using test::scenario_path;

TEST(Cli, CheckAcceptsShippedScenario) {
  const auto r = run_tasksync("check " + scenario_path("paper-sim-delay25.yaml"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("max dT/dt 0.250"), std::string::npos) << r.output;
}

TEST(Cli, BadInputExitsWithTwoAndNamesTheField) {
  auto r = run_tasksync("check " + scenario_path("paper-sim-delay25.yaml") + " --set sync.d=0.95");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("eq. 24"), std::string::npos) << r.output;
  r = run_tasksync("sim /nonexistent/scenario.yaml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot read"), std::string::npos) << r.output;
  r = run_tasksync("frobnicate");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run_tasksync("sim");
  EXPECT_EQ(r.status, 2) << r.output;
}

TEST(Cli, SimWritesOutputsAndPrintsSummary) {
  const test::TempDir dir;
  const auto r = run_tasksync("sim " + scenario_path("paper-sim-delay25.yaml") + " --set duration=1 --out " +
                              dir.path().string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("paper-sim-delay25"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "timeseries.csv"));
}

TEST(Cli, FailedRunExitsWithOne) {
  const test::TempDir dir;
  const auto r = run_tasksync("sim " + scenario_path("paper-sim-sync.yaml") +
                              " --set 'trajectory.offset=[6.0, 6.0]' --out " + dir.path().string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("run failed"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace tasksync

namespace tasksync {
namespace {

// `tasksync report`: every figure as PNG and SVG, non-empty, and an index.html whose every
// reference exists.
TEST(Cli, ReportRendersEveryFigure) {
  const test::TempDir a, b;
  for (const auto& [dir, law] : {std::pair{&a, "eq25"}, std::pair{&b, "eq17"}}) {
    const auto r = test::run_tasksync("sim " + test::scenario_path("paper-sim-delay25.yaml") +
                                      " --set duration=2 --set sync.law=" + law + " --out " + dir->path().string());
    ASSERT_EQ(r.status, 0) << r.output;
  }
  const auto r = test::run_tasksync("report " + a.path().string() + " " + b.path().string());
  ASSERT_EQ(r.status, 0) << r.output;
  for (const char* name : {"paths", "joints_agent1", "joints_agent4", "manipulability", "sync_errors",
                           "tracking_errors", "sync_torque", "theta_hat", "delays"}) {
    for (const char* ext : {".png", ".svg"}) {
      const auto file = a.path() / (std::string(name) + ext);
      ASSERT_TRUE(std::filesystem::exists(file)) << file;
      EXPECT_GT(std::filesystem::file_size(file), 1000u) << file;
    }
  }
  std::ifstream in(a.path() / "index.html");
  const std::string page((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(page.find("paper-sim-delay25"), std::string::npos);
  size_t references = 0;
  for (size_t at = page.find("src='"); at != std::string::npos; at = page.find("src='", at + 1)) {
    const size_t end = page.find('\'', at + 5);
    EXPECT_TRUE(std::filesystem::exists(a.path() / page.substr(at + 5, end - at - 5))) << page.substr(at, 40);
    ++references;
  }
  EXPECT_EQ(references, 9u);
}

TEST(Cli, ReportRejectsADirectoryWithoutRunOutputs) {
  const test::TempDir empty;
  const auto r = test::run_tasksync("report " + empty.path().string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("summary.json"), std::string::npos);
}

}  // namespace
}  // namespace tasksync
