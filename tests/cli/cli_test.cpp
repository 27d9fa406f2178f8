// The tasksync binary as a user runs it: exit status 0 / 1 / 2 and messages naming the problem.

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numeric>
#include <sstream>
#include <regex>

#include "runtime/run_helpers.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync {
namespace {

using test::run_tasksync;
using test::scenario_path;

TEST(Cli, CheckAcceptsShippedScenario) {
  const auto r = run_tasksync("check " + scenario_path("paper-sim-delay25.yaml"));
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("max dT/dt 0.250"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("graph: balanced, strongly connected, lambda2 2, diameter 2"), std::string::npos) << r.output;
}

// The contract of docs/scenarios.md, "check --json", on the paper's ring 1-2-3-4-1.
TEST(Cli, CheckJsonListsAgentsLinksAndGraphFacts) {
  const auto r = run_tasksync("check " + scenario_path("paper-sim-delay25.yaml") + " --json");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  EXPECT_EQ(j["name"], "paper-sim-delay25");
  EXPECT_EQ(j["file"], scenario_path("paper-sim-delay25.yaml"));
  ASSERT_EQ(j["agents"].size(), 4u);
  const std::vector<int> dofs{3, 2, 2, 3};
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(j["agents"][i]["id"], i + 1);
    EXPECT_EQ(j["agents"][i]["plant"], "planar_arm");
    EXPECT_EQ(j["agents"][i]["dof"], dofs[i]);
  }
  // `between: [a, b]` gives a -> b, then b -> a, in file order.
  const std::vector<std::pair<int, int>> expected{{1, 2}, {2, 1}, {2, 3}, {3, 2}, {3, 4}, {4, 3}, {4, 1}, {1, 4}};
  ASSERT_EQ(j["links"].size(), expected.size());
  for (size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(j["links"][k]["from"], expected[k].first) << k;
    EXPECT_EQ(j["links"][k]["to"], expected[k].second) << k;
  }
  EXPECT_EQ(j["balanced"], true);
  EXPECT_EQ(j["strongly_connected"], true);
  EXPECT_NEAR(j["lambda2"].get<double>(), 2.0 - 2.0 * std::cos(2.0 * M_PI / 4), 1e-9);  // undirected C_4
  EXPECT_EQ(j["diameter"], 2);
  EXPECT_EQ(j["law"], "eq25");
  EXPECT_EQ(j["duration"], 20.0);
  EXPECT_EQ(j["dt"], 0.001);
}

TEST(Cli, CheckJsonOfAGeneratedFleet) {
  const auto r = run_tasksync("check " + scenario_path("fleet-ring-16.yaml") + " --json --set fleet.count=12");
  ASSERT_EQ(r.status, 0) << r.output;
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j["agents"].size(), 12u);
  EXPECT_EQ(j["agents"][11]["id"], 12);
  EXPECT_EQ(j["agents"][11]["dof"], 3);  // template 4 of 4
  EXPECT_EQ(j["links"].size(), 24u);
  EXPECT_NEAR(j["lambda2"].get<double>(), 2.0 - 2.0 * std::cos(2.0 * M_PI / 12), 1e-9);
  EXPECT_EQ(j["diameter"], 6);
}

TEST(Cli, BadFleetOrTopologyExitsWithTwoNamingTheKey) {
  for (const auto& [set, key] : {std::pair{"fleet.count=0", "fleet.count"}, std::pair{"topology.type=mesh", "topology.type"},
                                 std::pair{"topology.type=complete --set fleet.count=18", "topology"}}) {
    const auto r = run_tasksync("check " + scenario_path("fleet-ring-16.yaml") + " --json --set " + set);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(std::string("fleet-ring-16.yaml: ") + key), std::string::npos) << r.output;
  }
}

TEST(Cli, BadInputExitsWithTwoAndNamesTheField) {
  for (const char* json : {"", " --json"}) {
    const auto r = run_tasksync("check " + scenario_path("paper-sim-delay25.yaml") + json + " --set sync.d=0.95");
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find("eq. 24"), std::string::npos) << r.output;
  }
  auto r = run_tasksync("sim /nonexistent/scenario.yaml");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("cannot read"), std::string::npos) << r.output;
  r = run_tasksync("frobnicate");
  EXPECT_EQ(r.status, 2) << r.output;
  r = run_tasksync("sim");
  EXPECT_EQ(r.status, 2) << r.output;
}

// Ports are 0 (any free port) or 1-65535; a value beyond is refused, not wrapped (99999 used to
// serve 34463), and a port that is taken is named.
TEST(Cli, StatusPortOutOfRangeOrTakenIsNamed) {
  const std::string scenario = scenario_path("paper-sim-delay25.yaml");
  for (const char* port : {"99999", "-1", "65536"}) {
    const auto r = run_tasksync(std::string("run ") + scenario + " --status-port " + port + " --set duration=0.1");
    EXPECT_EQ(r.status, 2) << port << ": " << r.output;
    EXPECT_NE(r.output.find("--status-port"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("not in range 0 to 65535"), std::string::npos) << r.output;
  }
  const int listener = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  ASSERT_EQ(bind(listener, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(listen(listener, 1), 0);
  socklen_t length = sizeof address;
  getsockname(listener, reinterpret_cast<sockaddr*>(&address), &length);
  const std::string taken = std::to_string(ntohs(address.sin_port));
  // Refused as bad input before anything is written, by the coordinator and by the launcher.
  const test::TempDir dir;
  for (const char* command : {"coordinator", "run"}) {
    const std::filesystem::path out = dir.path() / command;
    const auto r = run_tasksync(std::string(command) + " " + scenario + " --out " + out.string() + " --run-id taken" +
                                std::to_string(getpid()) + " --status-port " + taken);
    EXPECT_EQ(r.status, 2) << command << ": " << r.output;
    EXPECT_NE(r.output.find("--status-port " + taken + ": cannot serve 127.0.0.1:" + taken), std::string::npos)
        << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << command;
  }
  close(listener);
}

// A command refused at the check stage (exit 2) creates nothing (issue 27): no --out directory
// when there was none, and one that holds a run stays byte for byte as it was.
TEST(Cli, RefusedCommandsLeaveTheirOutAsItWas) {
  const std::string scenario = scenario_path("paper-sim-delay25.yaml");
  const std::vector<std::string> refused{
      "sim " + scenario + " --set sync.d=0.95",
      "sim /nonexistent/scenario.yaml",
      "sim " + scenario + " --set fleet.count=3",
      "run " + scenario + " --set sync.d=0.95",
      "run " + scenario + " --dds-config nosuch",
      "run " + scenario + " --status-port 99999",
      "coordinator " + scenario + " --set sync.d=0.95",
      "coordinator " + scenario + " --dds-config nosuch",
  };
  const test::TempDir dir;
  const std::filesystem::path out = dir.path() / "out";
  for (const std::string& command : refused) {
    const auto r = run_tasksync(command + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << command << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << command;
  }
  ASSERT_EQ(run_tasksync("sim " + scenario + " --set duration=0.2 --out " + out.string()).status, 0);
  const auto before = test::tree_listing(out);
  ASSERT_TRUE(before.count("summary.json"));
  for (const std::string& command : refused) {
    const auto r = run_tasksync(command + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << command << ": " << r.output;
    EXPECT_EQ(test::tree_listing(out), before) << command;
  }
}

// Counts and lengths that must be positive say so, whatever the option (CLI11's own check would
// print DBL_MAX in 309 digits as the range's end).
TEST(Cli, NonPositiveCountsAndLengthsAreNamedPlainly) {
  const std::string scenario = scenario_path("paper-sim-delay25.yaml");
  for (const auto& [args, expected] : std::vector<std::pair<std::string, std::string>>{
           {"run " + scenario + " --timeout 0", "--timeout: expected a positive number, got 0"},
           {"sweep x.yaml --jobs -1", "--jobs: expected a positive number, got -1"},
           {"ps --wait nan", "--wait: expected a positive number, got nan"},
           {"echo 1 --count 0", "--count: expected a positive number, got 0"}}) {
    const auto r = run_tasksync(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << ": " << r.output;
    EXPECT_LT(r.output.size(), 200u) << r.output;
  }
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

// An output that cannot be written (here timeseries.csv on a full disk, /dev/full) fails the
// run: exit 1, and summary.json, written last, says which file and why.
TEST(Cli, UnwritableOutputFailsTheRunAndSummaryJsonSaysWhich) {
  const test::TempDir dir;
  std::filesystem::create_symlink("/dev/full", dir.path() / "timeseries.csv");
  const auto r = run_tasksync("sim " + scenario_path("paper-sim-delay25.yaml") + " --set duration=1 --out " +
                              dir.path().string());
  EXPECT_EQ(r.status, 1) << r.output;
  const std::string expected = (dir.path() / "timeseries.csv").string() + ": write failed";
  EXPECT_NE(r.output.find(expected), std::string::npos) << r.output;
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(s["status"], "failed");
  EXPECT_EQ(s["error"], expected);
  EXPECT_EQ(s["steps"], 1001);  // the run itself went to its end
}

// summary.json keys its agents by id string (1, 10, 11, ..., 2); the printed table is in id order.
TEST(Cli, SummaryListsAgentsInIdOrder) {
  const test::TempDir dir;
  const auto r = run_tasksync("sim " + scenario_path("fleet-ring-16.yaml") + " --set duration=0.05 --out " +
                              dir.path().string());
  ASSERT_EQ(r.status, 0) << r.output;
  std::istringstream lines(r.output);
  std::vector<int> ids;
  bool in_table = false;
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("  agent ", 0) == 0) {
      in_table = true;
    } else if (line.rfind("  pair ", 0) == 0) {
      break;
    } else if (in_table) {
      ids.push_back(std::stoi(line));
    }
  }
  std::vector<int> expected(16);
  std::iota(expected.begin(), expected.end(), 1);
  EXPECT_EQ(ids, expected) << r.output;
}

TEST(Cli, VersionNamesTheSourceTreesRevision) {
  const std::string source = std::filesystem::path(TASKSYNC_SCENARIO_DIR).parent_path().parent_path().string();
  const auto git = test::run_command("git -C " + source + " rev-parse --short=12 HEAD 2>&1");
  if (git.status != 0) GTEST_SKIP() << "not a git checkout: " << git.output;
  const auto r = run_tasksync("--version");
  ASSERT_EQ(r.status, 0) << r.output;
  const std::string revision = git.output.substr(0, git.output.find('\n'));
  EXPECT_EQ(r.output.rfind("tasksync " + build_info().version + " (git " + revision, 0), 0u) << r.output;
  for (const char* library : {"Cyclone DDS 0.", "Protobuf    3.", "Eigen       3."}) {
    EXPECT_NE(r.output.find(library), std::string::npos) << r.output;
  }
}

// `check --resolved` prints a file that runs as the original with its --set did: same hash, same numbers.
TEST(Cli, ResolvedScenarioRunsLikeTheOriginal) {
  const test::TempDir dir;
  const std::string sets = " --set duration=0.5 --set sync.Ks=5 --set agents.1.q0=[0.4,0.9]";
  const auto resolved = test::run_command(std::string(TASKSYNC_BIN) + " check " + scenario_path("paper-sim-delay25.yaml") +
                                          sets + " --resolved");
  ASSERT_EQ(resolved.status, 0) << resolved.output;
  const std::string file = dir.write("resolved.yaml", resolved.output);
  ASSERT_EQ(run_tasksync("sim " + scenario_path("paper-sim-delay25.yaml") + sets + " --out " + (dir.path() / "a").string()).status, 0);
  ASSERT_EQ(run_tasksync("sim " + file + " --out " + (dir.path() / "b").string()).status, 0);
  const nlohmann::json a = test::read_json(dir.path() / "a/summary.json"), b = test::read_json(dir.path() / "b/summary.json");
  EXPECT_EQ(a["scenario_sha256"], b["scenario_sha256"]);
  EXPECT_EQ(a["run_id"], b["run_id"]);
  EXPECT_EQ(test::read_file(dir.path() / "a/timeseries.csv"), test::read_file(dir.path() / "b/timeseries.csv"));
  ASSERT_EQ(run_tasksync("sim " + scenario_path("paper-sim-delay25.yaml") + " --set duration=0.5 --out " +
                         (dir.path() / "c").string()).status, 0);
  EXPECT_NE(a["scenario_sha256"], test::read_json(dir.path() / "c/summary.json")["scenario_sha256"]);
}

// `help [CMD]` prints what --help prints; an unknown CMD is bad input, named with the known ones.
TEST(Cli, HelpPrintsTheHelpOfTasksyncOrOfOneCommand) {
  const auto top = run_tasksync("help");
  ASSERT_EQ(top.status, 0) << top.output;
  EXPECT_EQ(top.output, run_tasksync("--help").output);
  for (const char* command : {"sim", "run", "sweep-report", "help"}) {
    EXPECT_NE(top.output.find("\n  " + std::string(command) + " "), std::string::npos) << command << top.output;
  }
  const auto sim = run_tasksync("help sim");
  ASSERT_EQ(sim.status, 0) << sim.output;
  EXPECT_NE(sim.output.find("--out TEXT"), std::string::npos) << sim.output;
  EXPECT_NE(sim.output.find("--run-id TEXT"), std::string::npos) << sim.output;
  EXPECT_EQ(sim.output, run_tasksync("sim --help").output);
  const auto unknown = run_tasksync("help nosuch");
  EXPECT_EQ(unknown.status, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("help nosuch: no such command"), std::string::npos) << unknown.output;
  EXPECT_NE(unknown.output.find("sim, check, report, sweep, sweep-report, run"), std::string::npos) << unknown.output;
}

TEST(Cli, FailedRunExitsWithOne) {
  const test::TempDir dir;
  const auto r = run_tasksync("sim " + scenario_path("paper-sim-sync.yaml") +
                              " --set controller.gamma_inv=1.0 --out " + dir.path().string());
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("run failed"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace tasksync

namespace tasksync {
namespace {

// `tasksync report`: every figure as PNG and SVG, non-empty, an index.html whose every
// reference exists, and the replay page it links with the run embedded.
// A real-time run can lack rows of one agent (a late telemetry batch): the sync error figure
// pairs the rows both agents have.
TEST(Cli, ReportDrawsARunWithMissingRows) {
  const test::TempDir dir;
  ASSERT_EQ(run_tasksync("sim " + scenario_path("paper-sim-delay25.yaml") + " --set duration=2 --out " +
                         dir.path().string()).status, 0);
  const std::string csv = test::read_file(dir.path() / "timeseries.csv");
  std::istringstream rows(csv);
  std::string line, kept;
  int dropped = 0;
  for (int n = 0; std::getline(rows, line); ++n) {
    // Agent 2's rows for t in (0.5, 1) s; the columns start "t,agent,".
    const double t = n == 0 ? 0.0 : std::stod(line);
    const bool agent2 = n > 0 && line.compare(line.find(',') + 1, 2, "2,") == 0;
    if (agent2 && t > 0.5 && t < 1.0) {
      ++dropped;
      continue;
    }
    kept += line + "\n";
  }
  ASSERT_GT(dropped, 40);
  dir.write("timeseries.csv", kept);
  const auto r = run_tasksync("report " + dir.path().string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_GT(std::filesystem::file_size(dir.path() / "sync_errors.png"), 1000u);
}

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
  EXPECT_NE(page.find("href='replay.html'"), std::string::npos);
  std::ifstream replay_in(a.path() / "replay.html");
  const std::string replay((std::istreambuf_iterator<char>(replay_in)), std::istreambuf_iterator<char>());
  const size_t data = replay.find("window.TASKSYNC_REPLAY = ");
  ASSERT_NE(data, std::string::npos);
  // The scene and the first and last rows of the run's timeseries are in it.
  EXPECT_NE(replay.find("\"scenario\": \"paper-sim-delay25\"", data), std::string::npos);
  std::ifstream csv(a.path() / "timeseries.csv");
  std::string line, first_row, last_row;
  std::getline(csv, line);
  std::getline(csv, first_row);
  while (std::getline(csv, line)) last_row = line;
  EXPECT_NE(replay.find(first_row, data), std::string::npos);
  EXPECT_NE(replay.find(last_row, data), std::string::npos);
  // Which code and which resolved scenario made the run: summary.json's provenance keys, in
  // index.html and in provenance.json beside the CSVs.
  const nlohmann::json summary = test::read_json(a.path() / "summary.json");
  const nlohmann::json provenance = test::read_json(a.path() / "provenance.json");
  EXPECT_EQ(provenance["files"], nlohmann::json({"summary.json", "timeseries.csv", "links.csv"}));
  for (const char* key : {"run_id", "tasksync_version", "git_revision", "scenario_sha256", "seed"}) {
    EXPECT_EQ(provenance.at(key), summary.at(key)) << key;
    const std::string shown = summary[key].is_string() ? summary[key].get<std::string>() : summary[key].dump();
    EXPECT_NE(page.find(std::string(key) + " <code>" + shown + "</code>"), std::string::npos) << key;
  }
}

// One line format on every process's stderr; --log-level filters it in the launcher and in the
// processes it starts alike.
TEST(Cli, LogLinesNameTimeProcessAndLevelAndLogLevelFiltersThem) {
  const auto missing = test::run_tasksync("check /nonexistent.yaml");
  EXPECT_EQ(missing.status, 2);
  EXPECT_TRUE(std::regex_search(missing.output, std::regex("^\\d{4}-\\d\\d-\\d\\dT\\d\\d:\\d\\d:\\d\\d\\.\\d{3}Z "
                                                           "tasksync error: /nonexistent.yaml: ")))
      << missing.output;
  EXPECT_EQ(test::run_tasksync("check /nonexistent.yaml --log-level loud").status, 2);
  const std::string run = "run " + test::scenario_path("paper-sim-delay25.yaml") + " --set duration=0.2 --out ";
  const test::TempDir info_dir, warn_dir;
  const auto info = test::run_tasksync(run + info_dir.path().string() + " --run-id loginfo" + std::to_string(getpid()));
  ASSERT_EQ(info.status, 0) << info.output;
  EXPECT_TRUE(std::regex_search(info.output, std::regex("Z coordinator info: START \\(virtual clock\\) at wall time ")))
      << info.output;
  const auto warn = test::run_tasksync(run + warn_dir.path().string() + " --run-id logwarn" + std::to_string(getpid()) +
                                       " --log-level warn");
  ASSERT_EQ(warn.status, 0) << warn.output;
  EXPECT_EQ(warn.output.find(" info: "), std::string::npos) << warn.output;
}

// Every form of docs/campaigns.md#figures reaches the script, options before or after DIR, and
// writes the figures it names into DIR/report; the script's own refusals exit 2.
TEST(Cli, SweepReportTakesEveryDocumentedForm) {
  const test::TempDir dir;
  dir.write("short.yaml", "extends: " + test::scenario_path("paper-sim-delay25.yaml") + "\nduration: 0.5\n");
  const std::string campaign = dir.write("campaign.yaml", R"(scenario: short.yaml
vary:
  sync.Ks: [5, 10]
  sync.law: [eq17, eq25]
metrics: [max(pairs.sync_error_rms), mean(agents.tracking_error_final)]
)");
  const std::string out = (dir.path() / "out").string();
  const auto swept = test::run_tasksync("sweep " + campaign + " --out " + out + " --jobs 2");
  ASSERT_EQ(swept.status, 0) << swept.output;
  const std::string rms = "max_pairs_sync_error_rms", tracking = "mean_agents_tracking_error_final";
  const std::vector<std::pair<std::string, std::vector<std::string>>> forms{
      {out, {rms + "_vs_sync_Ks", rms + "_vs_lambda2", tracking + "_vs_sync_Ks", tracking + "_vs_lambda2"}},
      {out + " --metric " + rms + " --x sync.law --by sync.Ks", {rms + "_vs_sync_law", rms + "_vs_lambda2"}},
      {out + " --x sync.Ks --facet sync.law --metric " + rms + " --metric " + tracking,
       {rms + "_vs_sync_Ks", rms + "_vs_lambda2", tracking + "_vs_sync_Ks", tracking + "_vs_lambda2"}},
      {"--metric " + tracking + " --x sync.law " + out, {tracking + "_vs_sync_law", tracking + "_vs_lambda2"}},
  };
  const std::filesystem::path report = dir.path() / "out/report";
  for (const auto& [args, figures] : forms) {
    std::filesystem::remove_all(report);
    const auto r = test::run_tasksync("sweep-report " + args);
    ASSERT_EQ(r.status, 0) << args << "\n" << r.output;
    EXPECT_TRUE(std::filesystem::exists(report / "index.html")) << args;
    for (const std::string& figure : figures) {
      for (const char* ext : {".png", ".svg"}) {
        const auto file = report / (figure + ext);
        ASSERT_TRUE(std::filesystem::exists(file)) << args << ": " << file;
        EXPECT_GT(std::filesystem::file_size(file), 1000u) << file;
      }
    }
    const auto files = std::distance(std::filesystem::directory_iterator(report), std::filesystem::directory_iterator());
    EXPECT_EQ(files, static_cast<long>(2 * figures.size() + 1)) << args;  // no figure of another metric
  }
  const auto r = test::run_tasksync("sweep-report " + out + " --x sync.d");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sync.d: expected a varied key"), std::string::npos) << r.output;
}

TEST(Cli, SweepReportRejectsWhatIsNotACampaign) {
  const test::TempDir empty;
  auto r = test::run_tasksync("sweep-report " + empty.path().string() + " --x sync.Ks");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(empty.path().string() + ": expected a campaign directory with campaign.sqlite"),
            std::string::npos) << r.output;
  r = test::run_tasksync("sweep-report --x sync.Ks");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("dir is required"), std::string::npos) << r.output;
  r = test::run_tasksync("sweep-report " + empty.path().string() + " --colour red");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--colour"), std::string::npos) << r.output;
  // A damaged database: named, with the way to rebuild it, and no traceback.
  std::ofstream(empty.path() / "plan.json") << R"({"varied_keys": [], "metrics": []})";
  std::ofstream(empty.path() / "campaign.sqlite") << std::string(4096, 'x');
  r = test::run_tasksync("sweep-report " + empty.path().string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("not a readable campaign directory"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("tasksync sweep --collect " + empty.path().string()), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("Traceback"), std::string::npos) << r.output;
}

TEST(Cli, ReportRejectsADirectoryWithoutRunOutputs) {
  const test::TempDir empty;
  const auto r = test::run_tasksync("report " + empty.path().string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("summary.json"), std::string::npos);
}

}  // namespace
}  // namespace tasksync
