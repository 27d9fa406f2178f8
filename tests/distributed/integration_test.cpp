// Real processes over real Cyclone DDS on loopback: `tasksync run` as a user runs it.

#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

#include "runtime/run_helpers.hpp"

extern char** environ;

namespace tasksync {
namespace {

using test::read_file;
using test::run_tasksync;
using test::scenario_path;

/// GET http://127.0.0.1:port/path with a plain socket; the whole response, or "" on failure.
std::string http_get(int port, const std::string& path) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  std::string response;
  if (connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0) {
    const std::string request = "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (write(fd, request.data(), request.size()) == static_cast<ssize_t>(request.size())) {
      char buffer[4096];
      for (ssize_t n; (n = read(fd, buffer, sizeof buffer)) > 0;) response.append(buffer, static_cast<size_t>(n));
    }
  }
  close(fd);
  return response;
}

/// Starts the tasksync binary in the background; its pid, or -1.
pid_t start_tasksync(const std::vector<std::string>& arguments) {
  std::vector<std::string> argv{TASKSYNC_BIN};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  return posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) == 0 ? pid : -1;
}

std::string run_id(const std::string& test) { return "it" + test + std::to_string(getpid()); }

/// Processes whose command line mentions `needle` (other than this test).
int processes_mentioning(const std::string& needle) {
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos || std::stoi(name) == getpid()) continue;
    std::string cmdline = read_file(entry.path() / "cmdline");
    std::replace(cmdline.begin(), cmdline.end(), '\0', ' ');
    if (cmdline.find(needle) != std::string::npos) ++count;
  }
  return count;
}

/// `run --clock virtual` and `sim` of one scenario must agree bit for bit.
void expect_run_equals_sim(const std::string& scenario, const std::string& id) {
  const test::TempDir run_dir, sim_dir;
  const auto run = run_tasksync("run " + scenario + " --clock virtual --run-id " + run_id(id) +
                                " --out " + run_dir.path().string());
  ASSERT_EQ(run.status, 0) << run.output;
  ASSERT_EQ(run_tasksync("sim " + scenario + " --out " + sim_dir.path().string()).status, 0);
  // The time series, byte for byte, and every summary number (JSON keeps full precision).
  EXPECT_EQ(read_file(run_dir.path() / "timeseries.csv"), read_file(sim_dir.path() / "timeseries.csv"));
  nlohmann::json a = test::read_json(run_dir.path() / "summary.json");
  nlohmann::json b = test::read_json(sim_dir.path() / "summary.json");
  EXPECT_EQ(a["mode"], "run");
  EXPECT_EQ(a["status"], "ok");
  for (const char* key : {"mode", "wall_seconds", "run_id", "telemetry_invalid", "telemetry_dropped"}) {
    a.erase(key);
    b.erase(key);
  }
  // Drops outside any link (run control, outputs from non-neighbours) exist only over DDS; a clean
  // run has none. The links' own invalid counts are compared with sim's below.
  for (const auto& [what, per_process] : a["rejected"].items()) {
    for (const auto& [process, reasons] : per_process.items()) {
      for (const auto& [reason, count] : reasons.items()) EXPECT_EQ(count, 0) << what << " " << process << " " << reason;
    }
  }
  a.erase("rejected");
  // Clock offsets exist only between processes; on one host none is worth a warning.
  EXPECT_EQ(a["warnings"], nlohmann::json::array());
  a.erase("warnings");
  for (auto& [agent_id, agent] : a["agents"].items()) {
    for (const char* key : {"clock_offset_s", "clock_offset_rtt_s", "clock_offset_exchanges", "clock_offset_warning"}) {
      agent.erase(key);
    }
  }
  // Run-only accounts of failures (docs/reliability.md): a clean run has none.
  EXPECT_EQ(a["telemetry_gaps"], nlohmann::json::object());
  EXPECT_TRUE(a["coordinator_gap"].is_null());
  for (const auto& [agent_id, unsent] : a["telemetry_unsent"].items()) EXPECT_EQ(unsent, 0) << agent_id;
  // The coordinator's view of the live graph follows the weights the agents used, which the
  // links' `health` compares with sim's.
  for (const char* key : {"telemetry_gaps", "coordinator_gap", "telemetry_unsent", "live_graph"}) a.erase(key);
  for (auto& link : a["links"]) {  // wall-clock measurements: null in sim
    EXPECT_EQ(link["dds_liveliness_lost"], 0) << link;  // no deadline is set under the virtual clock
    for (const char* key : {"dds_deadline_missed", "dds_liveliness_lost", "dds_arrivals_overflowed", "network_latency_p50", "network_latency_p99", "network_latency_max",
                            "clock_offset_correction", "network_latency_corrected_p50",
                            "network_latency_corrected_p99", "network_latency_corrected_max"}) {
      link.erase(key);
    }
  }
  for (auto& link : b["links"]) {
    for (const char* key : {"network_latency_p50", "network_latency_p99", "network_latency_max"}) {
      EXPECT_TRUE(link[key].is_null());
      link.erase(key);
    }
  }
  EXPECT_EQ(a, b) << a.dump(1) << "\n---\n" << b.dump(1);
  EXPECT_EQ(read_file(run_dir.path() / "links.csv"), read_file(sim_dir.path() / "links.csv"));
}

// DESIGN.md, Time: with the virtual clock a distributed run gives the same numbers as `sim`.
TEST(Distributed, VirtualClockRunEqualsSim) {
  expect_run_equals_sim(scenario_path("paper-sim-delay25.yaml") + " --set duration=3", "virtual");
}

// A directed cycle 1 -> 2 -> 3 -> 4 -> 1 whose first link has no delay: agent 1 sends every step
// alone (lock-step), the others in batches as their delays allow; every agent waits on one
// in-neighbour only, so a batch held back while its sender waits would deadlock the cycle.
TEST(Distributed, VirtualClockRunEqualsSimOnADirectedCycleWithAZeroDelayLink) {
  expect_run_equals_sim(scenario_path("paper-sim-delay25.yaml") +
                            " --set duration=2"
                            " --set 'links=[{from: 1, to: 2},"
                            " {from: 2, to: 3, delay: {offset: 0.6, terms: [{amplitude: 0.5, omega: 0.5}]}},"
                            " {from: 3, to: 4, delay: {offset: 0.3, terms: [{amplitude: 0.2, omega: 0.5}]}},"
                            " {from: 4, to: 1, delay: {offset: 0.05}}]'",
                        "cycle");
}

// The same with every network model on: jitter, loss, bursts, duplication, reordering, faults.
TEST(Distributed, VirtualClockRunEqualsSimWithEveryNetworkModel) {
  expect_run_equals_sim(scenario_path("paper-sim-delay25-jitter.yaml") +
                            " --set duration=3"
                            " --set 'links.1.loss={kind: gilbert_elliott, good_to_bad: 0.01, bad_to_good: 0.3}'"
                            " --set links.2.duplicate=0.05"
                            " --set 'links.2.reorder={probability: 0.1, delay: 0.03}'"
                            " --set 'links.3.faults=[{kind: down, start: 1.0, end: 1.5},"
                            " {kind: delay_step, start: 2.0, end: 2.5, extra_delay: 0.2}]'",
                        "models");
}

// The core issue's convergence criteria, with looser bounds, over the wall clock.
TEST(Distributed, RealtimeClockConverges) {
  const test::TempDir dir;
  const auto run = run_tasksync("run " + scenario_path("paper-sim-delay25.yaml") + " --clock realtime --run-id " +
                                run_id("realtime") + " --out " + dir.path().string());
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(s["clock"], "realtime");
  for (const auto& [id, agent] : s["agents"].items()) {
    EXPECT_LT(agent["tracking_error_final"].get<double>(), 2e-2) << "agent " << id;
  }
  for (const auto& pair : s["pairs"]) EXPECT_LT(pair["sync_error_max_after_10s"].get<double>(), 5e-2) << pair;
  ASSERT_EQ(s["loop"].size(), 4u);
  for (const auto& [id, loop] : s["loop"].items()) EXPECT_EQ(loop["steps"], 20001) << id;
  for (const auto& link : s["links"]) {
    EXPECT_GT(link["received"].get<long>(), 19000) << link;  // best effort, but loopback
    EXPECT_GE(link["delay_measured_p50"].get<double>(), 0.1) << link;
  }
  // The delay the controller saw follows the configured T(t) within 1 ms (the 1 kHz step) plus
  // the real latency, at the 99th percentile, on every link.
  const test::Csv links = test::read_csv(dir.path() / "links.csv");
  for (const auto& link : s["links"]) {
    std::vector<double> excess;
    for (size_t k = 0; k < links.rows(); ++k) {
      const double effective = links.columns.at("delay_effective")[k];
      const double configured = links.columns.at("delay_configured")[k];
      // Before t = T(t) the law uses r_j(0): the age is t, not T (the paper's convention).
      if (links.columns.at("from")[k] != link["from"] || links.columns.at("to")[k] != link["to"] ||
          std::isnan(effective) || links.columns.at("t")[k] < configured) continue;
      excess.push_back(std::abs(effective - configured));
    }
    ASSERT_GT(excess.size(), 1800u);
    std::sort(excess.begin(), excess.end());
    const double p99 = excess[excess.size() * 99 / 100];
    EXPECT_LE(p99, 0.001 + link["network_latency_p99"].get<double>()) << link;
  }
}

// Section V.B as the paper ran it: three Omnis, each its own process at 1 kHz on the wall clock,
// exchanging r_i over DDS under the time-varying delays with eq. 25 (15 s of the 40 s scenario).
TEST(Distributed, OmniExperimentConvergesOverDdsInRealTime) {
  const test::TempDir dir;
  const auto run = run_tasksync("run " + scenario_path("omni-experiment-delay25.yaml") +
                                " --set duration=15 --clock realtime --run-id " + run_id("omni") + " --out " +
                                dir.path().string());
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(s["clock"], "realtime");
  ASSERT_EQ(s["agents"].size(), 3u);
  for (const auto& [id, agent] : s["agents"].items()) {
    EXPECT_EQ(agent["dof"], 3);
    EXPECT_LT(agent["tracking_error_max_after_10s"].get<double>(), 0.005) << "agent " << id;
  }
  for (const auto& pair : s["pairs"]) {
    EXPECT_LT(pair["sync_error_rms_after_5s"].get<double>(), 0.6 * pair["sync_error_rms"].get<double>()) << pair;
    EXPECT_LT(pair["sync_error_max_after_10s"].get<double>(), 0.003) << pair;
  }
  ASSERT_EQ(s["links"].size(), 3u);  // the directed cycle
  for (const auto& link : s["links"]) EXPECT_GT(link["received"].get<long>(), 14000) << link;
}

// Over real DDS on the wall clock, with jitter that reorders and 5 % loss: the jitter buffer keeps
// the effective delay's rate <= 1 on every link (eq. 22's premise) and eq. 25 stays bounded.
TEST(Distributed, RealtimeJitterBufferKeepsEq22) {
  const test::TempDir dir;
  const auto run = run_tasksync("run " + scenario_path("paper-sim-delay25-jitter.yaml") +
                                " --set duration=10 --clock realtime --run-id " + run_id("rtjitter") + " --out " +
                                dir.path().string());
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  for (const auto& link : s["links"]) {
    EXPECT_LE(link["effective_delay_rate_max"].get<double>(), 1.0 + 1e-9) << link;
    EXPECT_GT(link["lost"].get<long>(), 0.03 * 10001) << link;  // the modelled 5 %
  }
  for (const auto& [id, agent] : s["agents"].items()) {
    EXPECT_LT(agent["tracking_error_final"].get<double>(), 5e-2) << "agent " << id;
  }
}

// Cyclone configs by shipped name, from --dds-config or TASKSYNC_DDS_CONFIG; a config variable that
// is not set is bad input named before anything starts (Cyclone would expand it to "").
TEST(Distributed, DdsConfigsByNameAndUnsetVariablesNamed) {
  const test::TempDir dir;
  const std::string scenario = scenario_path("paper-sim-delay25.yaml") + " --set duration=0.2";
  auto r = run_tasksync("run " + scenario + " --dds-config loopback --out " + dir.path().string());
  EXPECT_EQ(r.status, 0) << r.output;
  r = run_tasksync("agent " + scenario + " --id 1 --dds-config no-such-config");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--dds-config no-such-config: cannot read the file"), std::string::npos) << r.output;
  unsetenv("TASKSYNC_IFACE");
  setenv("TASKSYNC_DDS_CONFIG", "lan-unicast", 1);
  r = run_tasksync("agent " + scenario + " --id 1");
  unsetenv("TASKSYNC_DDS_CONFIG");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("TASKSYNC_DDS_CONFIG=lan-unicast: the config uses ${TASKSYNC_IFACE}, which is not set"),
            std::string::npos)
      << r.output;
}

// A config that cannot give each of the N + 1 processes a participant index on this host is
// refused before anything starts, naming the config and its limit: the 4-agent scenario needs 5.
TEST(Distributed, ConfigWithTooFewParticipantIndicesRefused) {
  const test::TempDir dir;
  const std::string scenario = scenario_path("paper-sim-delay25.yaml") + " --set duration=0.2";
  // Loopback only, as the built-in config; the index range as given.
  const auto config = [&](const std::string& name, const std::string& index, const std::string& max) {
    return dir.write(name, "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
                           "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
                           "<ParticipantIndex>" + index + "</ParticipantIndex>" + max +
                               "<Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery></Domain></CycloneDDS>");
  };
  const std::string four = config("four.xml", "auto", "<MaxAutoParticipantIndex>4</MaxAutoParticipantIndex>");
  auto r = run_tasksync("run " + scenario + " --dds-config " + four + " --run-id " + run_id("few"));
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("--dds-config " + four + ": Discovery/MaxAutoParticipantIndex 4 serves 4 processes per "
                          "host; expected at least 5; 5 tasksync processes share this host"),
            std::string::npos)
      << r.output;
  EXPECT_EQ(processes_mentioning(run_id("few")), 0);
  const std::string fixed = config("fixed.xml", "7", "");
  setenv("CYCLONEDDS_URI", ("file://" + fixed).c_str(), 1);
  r = run_tasksync("run " + scenario);
  unsetenv("CYCLONEDDS_URI");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("CYCLONEDDS_URI=file://" + fixed + ": Discovery/ParticipantIndex 7 gives every process"),
            std::string::npos)
      << r.output;
  // Five indices serve five processes (the limit is not off by one): the run goes ahead, in a
  // domain of its own so that other runs on the host take none of the five.
  const std::string five = config("five.xml", "auto", "<MaxAutoParticipantIndex>5</MaxAutoParticipantIndex>");
  r = run_tasksync("run " + scenario + " --domain 97 --dds-config " + five + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(r.status, 0) << r.output;
}

// The coordinator's NTP-style estimate of each agent's clock: on one host the offset is zero, so
// each estimate lies within its own error bound (half the round trip), and measured latencies
// are corrected by the offset difference of the link's ends.
TEST(Distributed, ClockOffsetsOnOneHostLieWithinTheirBound) {
  const test::TempDir dir;
  const auto run = run_tasksync("run " + scenario_path("paper-sim-delay25.yaml") +
                                " --set duration=1 --clock realtime --run-id " + run_id("clock") + " --out " +
                                dir.path().string());
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(s["warnings"], nlohmann::json::array());
  EXPECT_GT(s["start_wall_time"].get<double>(), 0.0);
  for (const auto& [id, agent] : s["agents"].items()) {
    EXPECT_EQ(agent["clock_offset_exchanges"], 8) << id;
    const double rtt = agent["clock_offset_rtt_s"].get<double>();
    EXPECT_GT(rtt, 0.0) << id;
    EXPECT_LE(std::abs(agent["clock_offset_s"].get<double>()), rtt / 2) << id;
    EXPECT_FALSE(agent["clock_offset_warning"].get<bool>()) << id;
  }
  for (const auto& link : s["links"]) {
    const double correction = s["agents"][std::to_string(link["to"].get<int>())]["clock_offset_s"].get<double>() -
                              s["agents"][std::to_string(link["from"].get<int>())]["clock_offset_s"].get<double>();
    EXPECT_DOUBLE_EQ(link["clock_offset_correction"].get<double>(), correction) << link;
    EXPECT_DOUBLE_EQ(link["network_latency_corrected_p50"].get<double>(),
                     link["network_latency_p50"].get<double>() - correction) << link;
  }
}

// The coordinator's live view during a run: JSON at /status, Prometheus text at /metrics.
TEST(Distributed, LiveViewServesStatusAndMetrics) {
  const test::TempDir dir;
  const int port = 20000 + getpid() % 20000;
  const std::string id = run_id("live");
  const pid_t pid = start_tasksync({"run", scenario_path("paper-sim-delay25.yaml"), "--set", "duration=6", "--clock",
                                     "realtime", "--run-id", id, "--status-port", std::to_string(port), "--out",
                                     dir.path().string()});
  ASSERT_GT(pid, 0);
  // Asked once the run is half a second in (discovery takes a varying while before START).
  const auto seconds_in = [](const std::string& response) {
    const size_t body = response.find("\r\n\r\n");
    if (body == std::string::npos) return -1.0;
    const nlohmann::json live = nlohmann::json::parse(response.substr(body + 4), nullptr, false);
    return live.is_object() && live.contains("t") && live["t"].is_number() ? live["t"].get<double>() : -1.0;
  };
  std::string status;
  for (int tries = 0; tries < 300 && seconds_in(status) <= 0.5; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    status = http_get(port, "/status");
  }
  const std::string metrics = http_get(port, "/metrics");
  const std::string missing = http_get(port, "/nothing");
  int raw = 0;
  ASSERT_EQ(waitpid(pid, &raw, 0), pid);
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);
  EXPECT_NE(metrics.find("200 OK"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("# TYPE tasksync_sync_error_meters gauge"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("tasksync_sync_error_meters{a=\"1\",b=\"2\"}"), std::string::npos) << metrics;
  EXPECT_NE(metrics.find("tasksync_tracking_error_meters{agent=\"4\"}"), std::string::npos) << metrics;
  // Provenance as an info gauge: labels equal to what summary.json says of this run.
  const nlohmann::json summary = test::read_json(dir.path() / "summary.json");
  EXPECT_NE(metrics.find("# TYPE tasksync_build_info gauge\ntasksync_build_info{version=\"" +
                         summary["tasksync_version"].get<std::string>() + "\",git_revision=\"" +
                         summary["git_revision"].get<std::string>() + "\",run_id=\"" + id + "\",scenario_sha256=\"" +
                         summary["scenario_sha256"].get<std::string>() + "\"} 1\n"),
            std::string::npos) << metrics;
  // Every counter is typed so and named ..._total (Prometheus's naming rule).
  EXPECT_NE(metrics.find("# TYPE tasksync_telemetry_dropped_total counter\ntasksync_telemetry_dropped_total "),
            std::string::npos) << metrics;
  for (size_t at = metrics.find("# TYPE "); at != std::string::npos; at = metrics.find("# TYPE ", at + 1)) {
    const std::string line = metrics.substr(at, metrics.find('\n', at) - at);
    if (line.ends_with(" counter")) {
      EXPECT_NE(line.find("_total counter"), std::string::npos) << line;
    }
  }
  const size_t body = status.find("\r\n\r\n");
  ASSERT_NE(body, std::string::npos) << status;
  const nlohmann::json live = nlohmann::json::parse(status.substr(body + 4));
  EXPECT_GT(live["t"].get<double>(), 0.5);
  EXPECT_LT(live["t"].get<double>(), 6.0);
  EXPECT_EQ(live["pairs"].size(), 4u);
  EXPECT_NE(missing.find("404"), std::string::npos);
}

// `ps` and `echo` against a running group of real processes: ps lists the coordinator and the 4
// agents with this run's id, live pids and their steps; echo prints agent 2's outputs, which
// are the r_i the coordinator records in timeseries.csv at the same steps.
TEST(Distributed, PsListsTheGroupAndEchoPrintsAnAgentsOutputs) {
  const test::TempDir dir;
  const std::string id = run_id("ps");
  const pid_t pid = start_tasksync({"run", scenario_path("paper-sim-delay25.yaml"), "--set", "duration=10", "--clock",
                                     "realtime", "--run-id", id, "--out", dir.path().string()});
  ASSERT_GT(pid, 0);
  nlohmann::json rows;
  const auto all_running = [&rows] {
    return rows.is_array() && rows.size() == 5 &&
           std::all_of(rows.begin(), rows.end(), [](const nlohmann::json& r) { return r["state"] == "running"; });
  };
  for (int tries = 0; tries < 120 && !all_running(); ++tries) {
    const test::CommandResult ps = run_tasksync("ps --json --wait 1 --run-id " + id);
    ASSERT_EQ(ps.status, 0) << ps.output;
    rows = nlohmann::json::parse(ps.output, nullptr, false);
  }
  ASSERT_TRUE(all_running()) << rows;
  char host[256] = {};
  gethostname(host, sizeof host - 1);
  std::vector<int> agents;
  for (const nlohmann::json& r : rows) {
    EXPECT_EQ(r["run_id"], id);
    EXPECT_EQ(r["host"], host);
    const int process = r["pid"].get<int>();
    EXPECT_NE(read_file("/proc/" + std::to_string(process) + "/cmdline").find(id), std::string::npos) << r;
    if (r["role"] == "coordinator") {
      EXPECT_EQ(r["id"], 0);
      EXPECT_TRUE(r["step"].is_null());
    } else {
      EXPECT_EQ(r["role"], "agent");
      agents.push_back(r["id"].get<int>());
      EXPECT_GE(r["step"].get<long>(), 0) << r;
    }
  }
  EXPECT_EQ(rows[0]["role"], "coordinator");
  EXPECT_EQ(agents, (std::vector<int>{1, 2, 3, 4}));

  const test::CommandResult echo = run_tasksync("echo 2 --json --count 100 --run-id " + id);
  ASSERT_EQ(echo.status, 0) << echo.output;
  std::vector<nlohmann::json> samples;
  std::stringstream lines(echo.output);
  for (std::string line; std::getline(lines, line);) samples.push_back(nlohmann::json::parse(line));
  ASSERT_EQ(samples.size(), 100u);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    EXPECT_EQ(samples[i]["agent"], 2);
    EXPECT_EQ(samples[i]["run_id"], id);
    ASSERT_EQ(samples[i]["r"].size(), 2u);
    if (i > 0) {
      EXPECT_GT(samples[i]["step"].get<long>(), samples[i - 1]["step"].get<long>());
    }
  }
  int raw = 0;
  ASSERT_EQ(waitpid(pid, &raw, 0), pid);
  ASSERT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0);
  // timeseries.csv has every 10th step, r printed to 9 digits.
  const test::Csv csv = test::read_csv(dir.path() / "timeseries.csv");
  int compared = 0;
  for (const nlohmann::json& sample : samples) {
    const long step = sample["step"].get<long>();
    for (std::size_t row = 0; row < csv.rows(); ++row) {
      if (csv.columns.at("agent")[row] != 2 || std::lround(csv.columns.at("t")[row] / 0.001) != step) continue;
      for (int k = 0; k < 2; ++k) {
        const double r = sample["r"][k].get<double>();
        EXPECT_NEAR(r, csv.columns.at("r" + std::to_string(k))[row], 1e-8 * std::max(1.0, std::abs(r))) << step;
      }
      ++compared;
    }
  }
  EXPECT_GE(compared, 5);  // of about 10: best-effort outputs may lose some
  // Gone with the run: nothing of it is left on the domain.
  const test::CommandResult after = run_tasksync("ps --json --wait 1 --run-id " + id);
  EXPECT_EQ(nlohmann::json::parse(after.output), nlohmann::json::array()) << after.output;
}

/// `tasksync run` of the paper's eq. 25 scenario in real time, in the background, into `dir`.
pid_t start_realtime_run(const std::string& id, const test::TempDir& dir) {
  return start_tasksync({"run", scenario_path("paper-sim-delay25.yaml"), "--clock", "realtime", "--run-id", id,
                         "--out", dir.path().string()});
}

TEST(Distributed, InterruptLeavesNoProcessAndAnIncompleteSummary) {
  const test::TempDir dir;
  const std::string id = run_id("interrupt");
  const pid_t pid = start_realtime_run(id, dir);
  ASSERT_GT(pid, 0);
  std::this_thread::sleep_for(std::chrono::seconds(4));
  EXPECT_EQ(processes_mentioning(id), 6);  // launcher, coordinator, 4 agents
  kill(pid, SIGINT);                       // as Ctrl-C, to the launcher
  int raw = 0;
  ASSERT_EQ(waitpid(pid, &raw, 0), pid);
  ASSERT_TRUE(WIFEXITED(raw));
  EXPECT_NE(WEXITSTATUS(raw), 0);
  EXPECT_EQ(processes_mentioning(id), 0);
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(s["status"], "incomplete");
  EXPECT_LT(s["steps"].get<long>(), 20001);
  EXPECT_GT(s["steps"].get<long>(), 100);
}

// A run id is one run's topics: a second coordinator or launcher with the id of a live run is
// refused (exit 2) before it starts anything or writes anything, and the live run goes on. A
// coordinator on this host whose process is gone is no longer live: its run can be taken over.
TEST(Distributed, SecondRunWithALiveRunIdIsRefused) {
  const test::TempDir dir;
  const std::string id = run_id("twice");
  const std::string scenario = scenario_path("paper-sim-delay25.yaml");
  const pid_t first = start_tasksync({"coordinator", scenario, "--run-id", id, "--out", (dir.path() / "first").string(),
                                      "--timeout", "60"});
  ASSERT_GT(first, 0);
  for (int i = 0; i < 50 && run_tasksync("ps --run-id " + id + " --wait 0.2").output.find("coordinator") ==
                                std::string::npos;
       ++i) {
  }
  for (const char* command : {"run", "coordinator"}) {
    const std::filesystem::path out = dir.path() / command;
    const auto r = run_tasksync(std::string(command) + " " + scenario + " --run-id " + id + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << command << ": " << r.output;
    EXPECT_NE(r.output.find("run id '" + id + "' is already live on DDS domain 0: its coordinator on host"),
              std::string::npos)
        << r.output;
    EXPECT_NE(r.output.find("(pid " + std::to_string(first) + ") is waiting"), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(out)) << command;
  }
  EXPECT_EQ(processes_mentioning(id), 1);  // the first coordinator alone: the launcher started no agent
  EXPECT_EQ(waitpid(first, nullptr, WNOHANG), 0);
  kill(first, SIGKILL);
  ASSERT_EQ(waitpid(first, nullptr, 0), first);
  // Its participant outlives it until the lease ends; its pid is gone, so it is not live.
  const auto takeover = run_tasksync("coordinator " + scenario + " --run-id " + id + " --timeout 1 --out " +
                                     (dir.path() / "takeover").string());
  EXPECT_EQ(takeover.status, 1) << takeover.output;  // no agent came within the second
  EXPECT_EQ(takeover.output.find("already live"), std::string::npos) << takeover.output;
}

// However the launcher dies, its children follow: each was started with PR_SET_PDEATHSIG, so the
// kernel sends them SIGTERM, and the coordinator still writes what it recorded.
TEST(Distributed, KilledLauncherLeavesNothingRunning) {
  const test::TempDir dir;
  const std::string id = run_id("sigkill");
  const pid_t pid = start_realtime_run(id, dir);
  ASSERT_GT(pid, 0);
  for (int tries = 0; tries < 100 && processes_mentioning(id) < 6; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_EQ(processes_mentioning(id), 6);  // launcher, coordinator, 4 agents
  std::this_thread::sleep_for(std::chrono::seconds(2));  // into the run
  kill(pid, SIGKILL);
  ASSERT_EQ(waitpid(pid, nullptr, 0), pid);
  // The orphans' own shutdown (a final summary, DDS teardown) is bounded by their grace periods.
  for (int tries = 0; tries < 150 && processes_mentioning(id) > 0; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(processes_mentioning(id), 0);
  const nlohmann::json s = test::read_json(dir.path() / "summary.json");
  EXPECT_EQ(s["status"], "incomplete");
}

// The launcher signals its children's process group, so what they started goes too: here each
// agent runs under a wrapper that keeps it as its own child. SIGTERM as soon as all are up, while
// they are still discovering each other, so no STOP of the coordinator ends the agents instead.
TEST(Distributed, TerminatedLauncherLeavesNoGrandchildRunning) {
  const test::TempDir dir;
  const std::string wrapper = dir.write("wrapper.sh", "#!/bin/sh\n\"$@\"\nexit $?\n");
  std::filesystem::permissions(wrapper, std::filesystem::perms::owner_all);
  const std::string id = run_id("group");
  const pid_t pid = start_tasksync({"run", scenario_path("paper-sim-delay25.yaml"), "--clock", "realtime", "--run-id",
                                     id, "--agent-wrapper", wrapper, "--out", dir.path().string()});
  ASSERT_GT(pid, 0);
  for (int tries = 0; tries < 200 && processes_mentioning(id) < 10; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(processes_mentioning(id), 10);  // launcher, coordinator, 4 wrappers, 4 agents
  kill(pid, SIGTERM);
  ASSERT_EQ(waitpid(pid, nullptr, 0), pid);
  // The launcher reaps the wrappers; the agents under them leave on their own signal. An orphan
  // would wait for START until --timeout (60 s).
  for (int tries = 0; tries < 100 && processes_mentioning(id) > 0; ++tries) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_EQ(processes_mentioning(id), 0);
}

// Under the virtual clock the launcher starts the agents SCHED_IDLE (docs/live-view.md), which
// their exec keeps: a wrapper records the policy it was started with, then becomes the agent.
// `--agent-priority normal` leaves them SCHED_OTHER.
TEST(Distributed, VirtualClockAgentsRunIdleUnlessToldOtherwise) {
  for (const std::string priority : {"idle", "normal"}) {
    const test::TempDir dir;
    const std::string wrapper =
        dir.write("wrapper.sh", "#!/bin/sh\nchrt -p $$ > \"$(dirname \"$0\")/policy.$$\"\nexec \"$@\"\n");
    std::filesystem::permissions(wrapper, std::filesystem::perms::owner_all);
    const auto run = run_tasksync("run " + scenario_path("paper-sim-delay25.yaml") + " --set duration=0.5 --run-id " +
                                  run_id("priority" + priority) + " --agent-wrapper " + wrapper +
                                  " --agent-priority " + priority + " --out " + (dir.path() / "out").string());
    ASSERT_EQ(run.status, 0) << run.output;
    int agents = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path())) {
      if (entry.path().filename().string().rfind("policy.", 0) != 0) continue;
      ++agents;
      EXPECT_NE(read_file(entry.path()).find(priority == "idle" ? "SCHED_IDLE" : "SCHED_OTHER"), std::string::npos)
          << priority << ": " << read_file(entry.path());
    }
    EXPECT_EQ(agents, 4) << priority;
  }
}

TEST(Distributed, AgentThatFailsToStartIsNamed) {
  const test::TempDir dir;
  // Starts every agent but agent 3.
  const std::string wrapper = dir.write("wrapper.sh", "#!/bin/sh\ncase \"$*\" in *\"--id 3\"*) exit 7;; esac\nexec \"$@\"\n");
  std::filesystem::permissions(wrapper, std::filesystem::perms::owner_all);
  const std::string id = run_id("failstart");
  const auto run = run_tasksync("run " + scenario_path("paper-sim-delay25.yaml") + " --run-id " + id +
                                " --agent-wrapper " + wrapper + " --out " + (dir.path() / "out").string());
  EXPECT_EQ(run.status, 1) << run.output;
  EXPECT_NE(run.output.find("agent 3 exited with status 7"), std::string::npos) << run.output;
  EXPECT_EQ(processes_mentioning(id), 0);
}

}  // namespace
}  // namespace tasksync

namespace tasksync {
namespace {

/// The columns of operator.csv but the last (wall_applied_ns: 0 outside real time), row by row.
std::string without_wall_applied(const std::string& csv) {
  std::string out;
  std::istringstream in(csv);
  for (std::string line; std::getline(in, line);) out += line.substr(0, line.rfind(',')) + "\n";
  return out;
}

// A scripted operator drags the leader in real time over DDS; the recording, replayed in `sim`,
// gives the leader the same commands at the same steps, and replayed by `run --clock virtual`
// gives sim's numbers bit for bit (docs/operator.md).
TEST(Distributed, OperatorRecordedInRealTimeReplaysInSimAndVirtualClock) {
  const test::TempDir live, sim, virtual_run, sim_again;
  const std::string scenario = scenario_path("operator-target.yaml");
  const std::string common = " --set duration=10.0";
  const auto run = run_tasksync("run " + scenario + common + " --set operator.script=operator-drag.txt --clock realtime --run-id " +
                                run_id("OperatorLive") + " --out " + live.path().string());
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json summary = test::read_json(live.path() / "summary.json");
  const nlohmann::json& op = summary["operator"];
  EXPECT_EQ(op["frames"], 301);
  EXPECT_EQ(op["frames_sent"], 301);
  // The control topic keeps the newest sample per writer: two frames published between two of the
  // leader's takes leave one (docs/operator.md, limits).
  EXPECT_LE(op["received"].get<long>(), 301);
  EXPECT_EQ(op["lost"], 0);  // no loss configured on the operator's link
  EXPECT_EQ(op["applied"].get<long>() + op["flood_dropped"].get<long>(), op["received"].get<long>());
  EXPECT_GT(op["applied"].get<long>(), 0);
  EXPECT_TRUE(op["latency_p50"].is_number());
  const std::string recorded = (live.path() / "operator.csv").string();
  ASSERT_EQ(run_tasksync("sim " + scenario + common + " --set operator.trace=" + recorded + " --out " + sim.path().string()).status, 0);
  EXPECT_EQ(without_wall_applied(read_file(recorded)), without_wall_applied(read_file(sim.path() / "operator.csv")));
  const auto replay = run_tasksync("run " + scenario + common + " --set operator.trace=" + recorded +
                                   " --clock virtual --run-id " + run_id("OperatorReplay") + " --out " +
                                   virtual_run.path().string());
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_EQ(read_file(sim.path() / "timeseries.csv"), read_file(virtual_run.path() / "timeseries.csv"));
  EXPECT_EQ(read_file(sim.path() / "operator.csv"), read_file(virtual_run.path() / "operator.csv"));
}


// A flood of operator frames (10 000 in 0.22 s, a script as the page would send them) costs DDS
// at most the leader's rate (operator-target: 100/s): the coordinator keeps the newest, counts
// the ones it replaced and never queues them. Under the virtual clock the coordinator's scenario
// time trails the agents' by a collect pass or more, so which commands the leader applies before
// its run ends is not fixed (docs/operator.md); OperatorConsoleTest pins that the newest goes out.
TEST(Distributed, OperatorFloodIsCutToTheLeadersRateBeforeDds) {
  const test::TempDir dir;
  const std::filesystem::path script = dir.path() / "flood.txt";
  constexpr int kFrames = 10000;
  {
    std::ofstream out(script);
    for (int k = 0; k < kFrames; ++k) {
      out << 1.0 + 2.2e-5 * k << R"( {"type":"operator","target":[1.3,)" << 0.9 + 1e-5 * k << R"(],"active":true})"
          << "\n";
    }
  }
  const auto run = run_tasksync("run " + scenario_path("operator-target.yaml") + " --set duration=2.0 --set operator.script=" +
                                script.string() + " --run-id " + run_id("OperatorFlood") + " --out " +
                                (dir.path() / "run").string());
  ASSERT_EQ(run.status, 0) << run.output;
  const nlohmann::json op = test::read_json(dir.path() / "run" / "summary.json")["operator"];
  EXPECT_EQ(op["frames"], kFrames);
  const long sent = op["frames_sent"].get<long>();
  EXPECT_GE(sent, 1);
  // Sent at scenario times in [1, 2] s, at least 10 ms apart.
  EXPECT_LE(sent, (2.0 - 1.0) / 0.01 + 1) << op;
  // Every valid frame was sent or replaced by a newer one: none waits at the end, none is queued.
  EXPECT_EQ(op["frames_superseded"].get<long>(), kFrames - sent) << op;
  EXPECT_LE(op["received"].get<long>(), sent);
}

// Force mode replays the same way: the shipped recording (commands are positions in either mode)
// through operator-force in `sim` and in `run --clock virtual`, bit for bit.
TEST(Distributed, OperatorForceReplayUnderTheVirtualClockEqualsSim) {
  const test::TempDir sim, virtual_run;
  const std::string scenario = scenario_path("operator-force.yaml");
  const std::string common = " --set duration=10.0 --set operator.trace=operator-trace.csv";
  ASSERT_EQ(run_tasksync("sim " + scenario + common + " --out " + sim.path().string()).status, 0);
  const auto replay = run_tasksync("run " + scenario + common + " --clock virtual --run-id " +
                                   run_id("OperatorForceReplay") + " --out " + virtual_run.path().string());
  ASSERT_EQ(replay.status, 0) << replay.output;
  EXPECT_EQ(read_file(sim.path() / "timeseries.csv"), read_file(virtual_run.path() / "timeseries.csv"));
  EXPECT_EQ(read_file(sim.path() / "operator.csv"), read_file(virtual_run.path() / "operator.csv"));
  EXPECT_GT(test::read_json(sim.path() / "summary.json")["operator"]["applied"].get<long>(), 0);
}

}  // namespace
}  // namespace tasksync
