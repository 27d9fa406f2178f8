// The tasksync binary as a user runs it: exit status 0 / 1 / 2 and messages naming the problem.

#include <gtest/gtest.h>

#include "run_helpers.hpp"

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
