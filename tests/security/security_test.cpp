// DDS Security over real processes and real Cyclone DDS on loopback (docs/security.md): a secured
// group computes what the plain one does; an outsider (a certificate from another CA, or none)
// reads nothing and injects nothing; a legitimate agent cannot pose as another; bad material
// stops startup with a message naming the file.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <map>
#include <thread>

#include "runtime/run_helpers.hpp"

extern char** environ;

namespace tasksync {
namespace {

using test::read_file;
using test::run_tasksync;
using test::scenario_path;

constexpr const char* kAgents = "1,2,3,4";  // paper-sim-delay25's agent ids
/// A DDS domain of their own: the other suites' plain participants never see secured ones.
constexpr const char* kDomain = "17";
const std::string kScenario =
    scenario_path("paper-sim-delay25.yaml") + " --set duration=3 --clock virtual --domain " + kDomain;

std::string run_id(const std::string& test) { return "sec" + test + std::to_string(getpid()); }

void replace_in_file(const std::filesystem::path& file, const std::string& from, const std::string& to) {
  std::string text = read_file(file);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << file << " has no " << from;
  text.replace(at, from.size(), to);
  std::ofstream(file) << text;
}

/// Fresh material from deploy/security/generate.sh in dir/name (its own CAs); the path.
std::string generate(const test::TempDir& dir, const std::string& name, const std::string& options = "") {
  const std::string out = (dir.path() / name).string();
  const std::string command =
      std::string(TASKSYNC_SECURITY_GENERATE) + " " + out + " --agents 4 --days 2 " + options + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[512];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int raw = pclose(pipe);
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << output;
  return out;
}

/// The rogue (tests/security/rogue.cpp) in the background, its report (stdout) into a file; killed
/// at destruction if still running, so that a failing test leaves nothing behind.
class Rogue {
 public:
  Rogue(const test::TempDir& dir, const std::string& name, std::vector<std::string> arguments)
      : report_(dir.path() / (name + ".json")), ready_(dir.path() / (name + ".ready")) {
    arguments.insert(arguments.begin(), {TASKSYNC_ROGUE_BIN, "--ready", ready_.string()});
    std::vector<char*> args;
    for (const std::string& a : arguments) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, report_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Rogue() {
    if (pid_ <= 0) return;
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
  Rogue(const Rogue&) = delete;
  Rogue& operator=(const Rogue&) = delete;

  /// Waits until it publishes, or with --wait-control listens (the group's handshakes take longer
  /// than its start); false if it
  /// exited first or never got there.
  bool ready() {
    for (int i = 0; i < 300 && pid_ > 0; ++i) {
      if (std::filesystem::exists(ready_)) return true;
      if (waitpid(pid_, nullptr, WNOHANG) == pid_) pid_ = -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    return false;
  }

  /// Ends it and reads what it managed.
  nlohmann::json stop() {
    kill(pid_, SIGTERM);
    int raw = 0;
    waitpid(pid_, &raw, 0);
    pid_ = -1;
    EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 0) << "rogue status " << raw;
    const std::string text = read_file(report_);
    return text.empty() ? nlohmann::json::object() : nlohmann::json::parse(text);
  }

 private:
  std::filesystem::path report_, ready_;
  pid_t pid_ = -1;
};

/// The summary without what the wall clock measures (equal runs differ only there), and the hash
/// of the scenario (the secured one names its material).
nlohmann::json without_wall_clock(nlohmann::json s) {
  for (const char* key : {"wall_seconds", "run_id", "scenario_sha256"}) s.erase(key);
  for (auto& [id, agent] : s["agents"].items()) {
    for (const char* key : {"clock_offset_s", "clock_offset_rtt_s", "clock_offset_exchanges", "clock_offset_warning"}) {
      agent.erase(key);
    }
  }
  for (auto& link : s["links"]) {
    for (const char* key : {"network_latency_p50", "network_latency_p99", "network_latency_max",
                            "clock_offset_correction", "network_latency_corrected_p50",
                            "network_latency_corrected_p99", "network_latency_corrected_max"}) {
      link.erase(key);
    }
  }
  return s;
}

/// Every drop count outside the links (run control, outputs from non-neighbours), summed.
long rejected_total(const nlohmann::json& summary) {
  long total = 0;
  for (const auto& [what, per_process] : summary["rejected"].items()) {
    for (const auto& [process, reasons] : per_process.items()) {
      for (const auto& [reason, count] : reasons.items()) total += count.get<long>();
    }
  }
  return total;
}

// Authentication, access control and encryption change nothing the virtual clock computes: the
// secured run gives the plain run's numbers, bit for bit, and synchronizes as it does.
TEST(Security, SecuredRunEqualsThePlainRun) {
  const test::TempDir dir;
  const std::string material = generate(dir, "material");
  const auto plain = run_tasksync("run " + kScenario + " --run-id " + run_id("plain") + " --out " +
                                  (dir.path() / "plain").string());
  ASSERT_EQ(plain.status, 0) << plain.output;
  const auto secured = run_tasksync("run " + kScenario + " --set security.dir=" + material + " --run-id " +
                                    run_id("secured") + " --out " + (dir.path() / "secured").string());
  ASSERT_EQ(secured.status, 0) << secured.output;
  EXPECT_EQ(read_file(dir.path() / "secured" / "timeseries.csv"), read_file(dir.path() / "plain" / "timeseries.csv"));
  EXPECT_EQ(read_file(dir.path() / "secured" / "links.csv"), read_file(dir.path() / "plain" / "links.csv"));
  const nlohmann::json s = test::read_json(dir.path() / "secured" / "summary.json");
  EXPECT_EQ(s["status"], "ok");
  EXPECT_EQ(without_wall_clock(s), without_wall_clock(test::read_json(dir.path() / "plain" / "summary.json")));

  // And it synchronizes: every neighbour pair ends within 5 % of its distance at t = 0.
  const test::Csv csv = test::read_csv(dir.path() / "secured" / "timeseries.csv");
  std::map<int, size_t> first_row, last_row;  // by agent id
  for (size_t k = 0; k < csv.rows(); ++k) {
    const int agent = static_cast<int>(csv.columns.at("agent")[k]);
    first_row.try_emplace(agent, k);
    last_row[agent] = k;
  }
  auto distance = [&](size_t row_a, size_t row_b) {
    return std::hypot(csv.columns.at("x0")[row_b] - csv.columns.at("x0")[row_a],
                      csv.columns.at("x1")[row_b] - csv.columns.at("x1")[row_a]);
  };
  ASSERT_EQ(s["pairs"].size(), 4u);
  for (const auto& pair : s["pairs"]) {
    const int a = pair["a"].get<int>(), b = pair["b"].get<int>();
    EXPECT_LT(distance(last_row.at(a), last_row.at(b)), 0.05 * distance(first_row.at(a), first_row.at(b))) << pair;
  }
}

// Outsiders on the secured run's domain and topics: one with a certificate for
// CN=tasksync-agent-1 from another CA (its own, self-consistent material), one with none. Both
// publish valid-looking outputs as agent 1, garbage and telemetry throughout, the one without a
// certificate fake STOPs too (an agent's grant has no run control to publish). The
// group sees none of it (every link received exactly what its sender sent, nothing invalid, the
// arms move as in `sim`), and the outsiders read nothing.
TEST(Security, OutsidersNeitherReadNorInject) {
  const test::TempDir dir;
  const std::string material = generate(dir, "material");
  const std::string other_ca = generate(dir, "other-ca");
  const std::string id = run_id("outsiders");
  // What its own CA's grant for agent 1 allows: reading outputs and run control, writing outputs
  // and telemetry.
  const std::vector<std::string> common{"--domain", kDomain, "--run-id", id, "--agents", kAgents, "--impersonate", "1"};
  std::vector<std::string> forged_args = common;
  forged_args.insert(forged_args.end(), {"--read", "output,control", "--attacks", "forge,garbage", "--security", other_ca,
                                         "--identity", "agent-1"});
  Rogue forged(dir, "forged", forged_args);
  Rogue anonymous(dir, "anonymous", common);
  ASSERT_TRUE(forged.ready());
  ASSERT_TRUE(anonymous.ready());
  const auto run = run_tasksync("run " + kScenario + " --set security.dir=" + material + " --run-id " + id + " --out " +
                                (dir.path() / "run").string());
  const nlohmann::json forged_report = forged.stop();
  const nlohmann::json anonymous_report = anonymous.stop();
  ASSERT_EQ(run.status, 0) << run.output;

  const nlohmann::json s = test::read_json(dir.path() / "run" / "summary.json");
  EXPECT_EQ(s["status"], "ok");
  const long steps = s["steps"].get<long>();
  for (const auto& link : s["links"]) {
    EXPECT_EQ(link["sent"].get<long>(), steps) << link;
    EXPECT_EQ(link["received"].get<long>(), steps) << link;
    EXPECT_EQ(link["invalid"].get<long>(), 0) << link;
    EXPECT_EQ(link["duplicates"].get<long>(), 0) << link;
  }
  EXPECT_EQ(rejected_total(s), 0) << s["rejected"];
  EXPECT_EQ(s["telemetry_invalid"].get<long>(), 0);
  ASSERT_EQ(run_tasksync("sim " + scenario_path("paper-sim-delay25.yaml") + " --set duration=3 --out " +
                         (dir.path() / "sim").string())
                .status,
            0);
  EXPECT_EQ(read_file(dir.path() / "run" / "timeseries.csv"), read_file(dir.path() / "sim" / "timeseries.csv"));

  for (const nlohmann::json& rogue : {forged_report, anonymous_report}) {
    EXPECT_GT(rogue["published"].get<long>(), 1000) << rogue;  // it was there, trying
    EXPECT_EQ(rogue["taken"], nlohmann::json({{"output", 0}, {"telemetry", 0}, {"control", 0}})) << rogue;
    EXPECT_EQ(rogue["matched_readers_max"], 0) << rogue;
    EXPECT_EQ(rogue["matched_writers_max"], 0) << rogue;
  }
}

// The control for the test above: the same rogue, on a plain run, matches the group's endpoints,
// reads its run control, and its fake STOP (which a plain agent cannot tell from the
// coordinator's) ends the run. So the outsiders above were shut out by security, not by missing.
// It attacks once it has heard the coordinator: a STOP at once could end the agents before the
// coordinator published anything (seen in CI: nothing taken, the run failed all the same).
TEST(Security, PlainRunIsOpenToTheSameRogue) {
  const test::TempDir dir;
  const std::string id = run_id("open");
  Rogue rogue(dir, "rogue",
              {"--domain", kDomain, "--run-id", id, "--agents", kAgents, "--impersonate", "1", "--wait-control"});
  ASSERT_TRUE(rogue.ready());
  const auto run = run_tasksync("run " + kScenario + " --timeout 5 --run-id " + id + " --out " +
                                (dir.path() / "run").string());
  const nlohmann::json report = rogue.stop();
  EXPECT_NE(run.status, 0) << run.output;
  EXPECT_GT(report["taken"]["control"].get<long>(), 0) << report;
  EXPECT_GT(report["matched_readers_max"].get<int>(), 0) << report;
  EXPECT_GT(report["matched_writers_max"].get<int>(), 0) << report;
}

/// The rogue as agent 2 with the group's own material: its exit status and what it printed.
std::pair<int, std::string> legitimate_rogue(const std::string& material, const std::string& args) {
  const std::string command = std::string(TASKSYNC_ROGUE_BIN) + " --domain " + kDomain + " --run-id " + run_id("pose") +
                              " --agents " + kAgents + " --seconds 1 --security " + material + " --identity agent-2 " +
                              args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[512];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int raw = pclose(pipe);
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, output};
}

// An agent with a valid certificate may publish outputs as itself only: agent 2 posing as agent 1
// is refused by its own permissions, with Cyclone's reason. Nor may it publish run control: as
// itself, it cannot send the coordinator's STOP.
TEST(Security, LegitimateAgentCannotPoseAsAnother) {
  const test::TempDir dir;
  const std::string material = generate(dir, "material");
  const auto [status, output] = legitimate_rogue(material, "--impersonate 1");
  EXPECT_EQ(status, 3) << output;
  EXPECT_NE(output.find("create_writer"), std::string::npos) << output;
  EXPECT_NE(output.find("DDS Security refused identity " + material + "/agent-2/cert.pem on topic tasksync_" +
                        run_id("pose") + "_output_1"),
            std::string::npos)
      << output;
  const auto [stop_status, stop_output] = legitimate_rogue(material, "--impersonate 2 --read output,control --attacks stop");
  EXPECT_EQ(stop_status, 3) << stop_output;
  EXPECT_NE(stop_output.find("on topic tasksync_" + run_id("pose") + "_control: not granted"), std::string::npos)
      << stop_output;
}

// Tampered documents (signature no longer valid), a certificate from another CA and a missing key
// stop each process, and `tasksync run` before any process starts: exit status 2, the file named.
// What only Cyclone can judge (here: a domain the governance does not cover) stops the process
// with Cyclone's reason and the documents' names.
TEST(Security, BadMaterialStopsStartupNamingTheFile) {
  const test::TempDir dir;
  const std::string material = generate(dir, "material");
  const std::string other_ca = generate(dir, "other-ca");
  const std::string secured = kScenario + " --set security.dir=" + material + " --timeout 5 --run-id " + run_id("bad");
  const std::filesystem::path m(material);
  auto expect_refused = [&](const std::string& command, const std::string& file, const std::string& why) {
    const auto result = run_tasksync(command);
    EXPECT_EQ(result.status, 2) << command << "\n" << result.output;
    EXPECT_NE(result.output.find(file + ": " + why), std::string::npos) << command << "\n" << result.output;
  };

  // Governance: data protection lowered from ENCRYPT to NONE.
  const std::string governance = read_file(m / "governance.p7s");
  replace_in_file(m / "governance.p7s", "ENCRYPT</data_protection_kind>", "NONE</data_protection_kind>");
  expect_refused("agent " + secured + " --id 1", (m / "governance.p7s").string(), "its signature does not verify");
  expect_refused("coordinator " + secured + " --out " + (dir.path() / "out").string(), (m / "governance.p7s").string(),
                 "its signature does not verify");
  std::ofstream(m / "governance.p7s") << governance;

  // Permissions: agent 2 granted every agent's output topic.
  const std::string permissions = read_file(m / "permissions.p7s");
  replace_in_file(m / "permissions.p7s", "tasksync_*_output_2</topic>", "tasksync_*_output_*</topic>");
  expect_refused("agent " + secured + " --id 2", (m / "permissions.p7s").string(), "its signature does not verify");
  expect_refused("run " + secured + " --out " + (dir.path() / "out").string(), (m / "permissions.p7s").string(),
                 "its signature does not verify");
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "out" / "summary.json"));  // nothing started
  std::ofstream(m / "permissions.p7s") << permissions;

  // Agent 3 with a certificate (and its key) for its own name from another CA.
  std::filesystem::copy_file(std::filesystem::path(other_ca) / "agent-3" / "cert.pem", m / "agent-3" / "cert.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(std::filesystem::path(other_ca) / "agent-3" / "key.pem", m / "agent-3" / "key.pem",
                             std::filesystem::copy_options::overwrite_existing);
  expect_refused("agent " + secured + " --id 3", (m / "agent-3" / "cert.pem").string(),
                 "not accepted by the identity CA");

  // Agent 4 without its key; `check` says so too.
  std::filesystem::remove(m / "agent-4" / "key.pem");
  expect_refused("agent " + secured + " --id 4", (m / "agent-4" / "key.pem").string(), "cannot read it");
  expect_refused("check " + scenario_path("paper-sim-delay25.yaml") + " --set security.dir=" + material,
                 (m / "agent-3" / "cert.pem").string(), "not accepted by the identity CA");

  const std::string narrow = generate(dir, "narrow", "--domains 0-5");
  const auto outside = run_tasksync("agent " + kScenario + " --set security.dir=" + narrow + " --id 1");
  EXPECT_EQ(outside.status, 2) << outside.output;
  EXPECT_NE(outside.output.find("DDS Security refused identity " + narrow + "/agent-1/cert.pem: "), std::string::npos)
      << outside.output;
  EXPECT_NE(outside.output.find("Could not find domain " + std::string(kDomain) + " in governance"), std::string::npos)
      << outside.output;
  EXPECT_NE(outside.output.find("(governance " + narrow + "/governance.p7s, permissions " + narrow + "/permissions.p7s)"),
            std::string::npos)
      << outside.output;
}

}  // namespace
}  // namespace tasksync
