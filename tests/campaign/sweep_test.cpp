// `tasksync sweep` as a user runs it, real processes: failed points recorded beside good ones,
// resume, --retry-failed, a second campaign refused, Ctrl-C, and every point equal to `tasksync
// sim` of its resolved scenario (docs/campaigns.md).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <chrono>
#include <functional>
#include <random>
#include <thread>

#include "runtime/run_helpers.hpp"
#include "tasksync/scenario/provenance.hpp"

extern char** environ;

namespace tasksync {
namespace {

using test::run_tasksync;
using test::scenario_path;
using test::TempDir;
using test::tree_listing;

std::vector<std::vector<std::string>> query(const std::filesystem::path& db_file, const std::string& sql) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::vector<std::vector<std::string>> rows;
  sqlite3_exec(
      db, sql.c_str(),
      [](void* out, int n, char** values, char**) {
        std::vector<std::string> row;
        for (int i = 0; i < n; ++i) row.push_back(values[i] ? values[i] : "NULL");
        static_cast<std::vector<std::vector<std::string>>*>(out)->push_back(row);
        return 0;
      },
      &rows, nullptr);
  sqlite3_close(db);
  return rows;
}

/// The one REAL a query gives, exactly (sqlite3_exec's text has 15 digits, SQL printf 16).
double query_real(const std::filesystem::path& db_file, const std::string& sql) {
  sqlite3* db = nullptr;
  sqlite3_stmt* stmt = nullptr;
  EXPECT_EQ(sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt, nullptr), SQLITE_OK) << sql;
  EXPECT_EQ(sqlite3_step(stmt), SQLITE_ROW) << sql;
  const double value = sqlite3_column_double(stmt, 0);
  sqlite3_finalize(stmt);
  sqlite3_close(db);
  return value;
}

std::string file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `sql` on the database as a user's sqlite3 would, to damage it.
void modify(const std::filesystem::path& db_file, const std::string& sql) {
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(db_file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
  EXPECT_EQ(sqlite3_exec(db, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
  sqlite3_close(db);
}

/// A vary: of `axes` keys with `values` values each: values^axes points, in a few hundred kB.
std::string grid(int axes, int values) {
  std::string text = "vary:\n";
  for (int a = 0; a < axes; ++a) {
    text += "  sync.key" + std::to_string(a) + ": [0";
    for (int v = 1; v < values; ++v) text += ", " + std::to_string(v);
    text += "]\n";
  }
  return text;
}

size_t point_files(const std::filesystem::path& dir) {
  size_t n = 0;
  if (!std::filesystem::exists(dir / "runs")) return 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "runs")) n += std::filesystem::exists(entry.path() / "point.json");
  return n;
}

/// A campaign over a short copy of the paper's delay scenario: sync.d = 0.95 violates eq. 24, so
/// `check` refuses half the points.
class Sweep : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_.write("short.yaml", "extends: " + scenario_path("paper-sim-delay25.yaml") + "\nduration: 1.0\n");
    campaign_ = dir_.write("campaign.yaml", R"(scenario: short.yaml
repeat: 2
vary:
  sync.Ks: [5, 10]
  sync.d: [0.5, 0.95]
metrics: [sync_settle_time, max(pairs.sync_error_rms), mean(agents.tracking_error_final)]
)");
    out_ = dir_.path() / "out";
  }
  test::CommandResult sweep(const std::string& extra = "") {
    return run_tasksync("sweep " + campaign_ + " --out " + out_.string() + " --jobs 2 " + extra);
  }
  std::filesystem::path db() const { return out_ / "campaign.sqlite"; }

  TempDir dir_;
  std::string campaign_;
  std::filesystem::path out_;
};

TEST_F(Sweep, RecordsFailedPointsBesideGoodOnesAndResumesWhatIsMissing) {
  auto r = sweep();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("8 points, 0 recorded (0 failed), 8 to run"), std::string::npos) << r.output;
  auto rows = query(db(), "SELECT sync_d, status, error, lambda2 FROM runs ORDER BY point");
  ASSERT_EQ(rows.size(), 8u);
  for (const auto& row : rows) {
    if (row[0] == "0.5") {
      EXPECT_EQ(row[1], "ok");
      EXPECT_EQ(row[2], "NULL");
      EXPECT_EQ(std::stod(row[3]), 2.0);  // the ring of four: 2 - 2 cos(pi/2)
    } else {
      EXPECT_EQ(row[1], "failed");
      EXPECT_NE(row[2].find("violates eq. 24"), std::string::npos) << row[2];
    }
  }
  EXPECT_EQ(query(db(), "SELECT tasksync_version, host FROM campaign").size(), 1u);
  std::ifstream csv(out_ / "results.csv");
  EXPECT_EQ(std::count(std::istreambuf_iterator<char>(csv), {}, '\n'), 9);

  r = sweep();  // everything recorded: nothing runs
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("8 recorded (4 failed), 0 to run"), std::string::npos) << r.output;

  // A point whose directory is gone runs again, and only it.
  const std::string gone = query(db(), "SELECT run_id FROM runs WHERE status = 'ok' AND point = 4")[0][0];
  const std::string before = file_bytes(out_ / "runs" / gone / "timeseries.csv");
  std::filesystem::remove_all(out_ / "runs" / gone);
  r = sweep();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("7 recorded (4 failed), 1 to run"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(gone), std::string::npos) << r.output;
  EXPECT_EQ(file_bytes(out_ / "runs" / gone / "timeseries.csv"), before);

  r = sweep("--retry-failed");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("8 recorded (4 failed), 4 to run"), std::string::npos) << r.output;
  EXPECT_EQ(query(db(), "SELECT count(*) FROM runs WHERE status = 'failed'")[0][0], "4");
}

TEST_F(Sweep, AnotherCampaignIntoTheSameDirectoryExitsWithTwo) {
  ASSERT_EQ(sweep().status, 0);
  const std::string other = dir_.write("other.yaml", "scenario: short.yaml\nvary: {sync.Ks: [7]}\nmetrics: [sync_settle_time]\n");
  const auto r = run_tasksync("sweep " + other + " --out " + out_.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("holds the campaign"), std::string::npos) << r.output;
  EXPECT_EQ(query(db(), "SELECT count(*) FROM runs")[0][0], "8");

  const auto bad = run_tasksync("sweep " + dir_.write("bad.yaml", "scenario: short.yaml\nmetrics: [x]\nrepeat: -1\n") +
                                " --out " + (dir_.path() / "bad").string());
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("bad.yaml: repeat: expected an integer >= 1"), std::string::npos) << bad.output;
}

// A sweep refused with exit 2 changes nothing on disk (issue 27): into a new --out it creates no
// directory, and a DIR that holds a campaign stays byte for byte as it was.
TEST_F(Sweep, RefusedSweepsLeaveTheTreeAsItWas) {
  const std::filesystem::path fresh = dir_.path() / "fresh";
  const std::vector<std::pair<std::string, std::string>> files{
      {"scenario: short.yaml\nrepeat: 0\nmetrics: [a]\n", "bad.yaml: repeat: expected an integer >= 1"},
      {"scenario: short.yaml\nvary: {sync.Ks: [5, 5]}\nmetrics: [a]\n", "bad.yaml: vary: points 0 and 1 resolve to the same"},
      {"scenario: short.yaml\n" + grid(3, 10000) + "metrics: [a]\n",
       "bad.yaml: vary: 1000000000000 points (10000 x 10000 x 10000 values x 1 repeat), and a campaign has at most 100000 "
       "(kMaxPoints)"},
      {"scenario: short.yaml\nrepeat: 3\n" + grid(5, 10000) + "metrics: [a]\n",  // 3e20 > 2^64
       "bad.yaml: vary: at least 2^64 points (10000 x 10000 x 10000 x 10000 x 10000 values x 3 repeats)"},
  };
  const auto before = tree_listing(dir_.path());
  for (const auto& [text, message] : files) {
    const auto r = run_tasksync("sweep " + dir_.write("bad.yaml", text) + " --out " + fresh.string());
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
    EXPECT_FALSE(std::filesystem::exists(fresh)) << message;
  }
  std::filesystem::remove(dir_.path() / "bad.yaml");
  EXPECT_EQ(tree_listing(dir_.path()), before);
  // 10^12 and 2^64 points were counted, not expanded: no child grew past what loading takes.
  rusage children{};
  getrusage(RUSAGE_CHILDREN, &children);
  EXPECT_LT(children.ru_maxrss, 256 * 1024) << "kB";

  const std::string no_sbatch = "PATH=/nonexistent " + std::string(TASKSYNC_BIN) + " sweep " + campaign_ +
                                " --executor slurm --out ";
  auto r = test::run_command(no_sbatch + fresh.string() + " 2>&1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("sbatch not found on PATH"), std::string::npos) << r.output;
  r = run_tasksync("sweep --collect " + fresh.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(fresh));

  // A DIR that holds the campaign: every refusal leaves it as it was.
  ASSERT_EQ(sweep().status, 0);
  const auto done = tree_listing(out_);
  const std::string other = dir_.write("other.yaml", "scenario: short.yaml\nvary: {sync.Ks: [7]}\nmetrics: [a]\n");
  for (const std::string& command : {"sweep " + other + " --out " + out_.string(),
                                     "sweep " + dir_.write("bad.yaml", "scenario: short.yaml\nmetrics: []\n") +
                                         " --out " + out_.string(),
                                     "sweep " + campaign_ + " --out " + out_.string() + " --slurm-tasks 2",
                                     "sweep --point 0123456789abcdef " + out_.string()}) {
    r = run_tasksync(command);
    EXPECT_EQ(r.status, 2) << command << ": " << r.output;
    EXPECT_EQ(tree_listing(out_), done) << command;
  }
  r = test::run_command(no_sbatch + out_.string() + " 2>&1");
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_EQ(tree_listing(out_), done);
  std::filesystem::remove(out_ / "plan.json");  // now the database is what refuses another campaign
  const auto without_plan = tree_listing(out_);
  r = run_tasksync("sweep " + other + " --out " + out_.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find(db().string() + ": holds the campaign"), std::string::npos) << r.output;
  EXPECT_EQ(tree_listing(out_), without_plan);
}

// Issue 27's example: a campaign refused with exit 2 locked its --out directory, and once the
// file was fixed the sweep said "holds the campaign same.yaml, not same.yaml".
TEST_F(Sweep, ARefusedCampaignLocksNothingAndAnEditedOneIsNamedByItsHash) {
  const std::filesystem::path out = dir_.path() / "same";
  const std::string same = dir_.write("same.yaml", "scenario: short.yaml\nvary: {sync.Ks: [5, 5]}\nmetrics: [a]\n");
  auto r = run_tasksync("sweep " + same + " --out " + out.string());
  ASSERT_EQ(r.status, 2) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
  const std::string fixed = "scenario: short.yaml\nvary: {sync.Ks: [5, 6]}\nmetrics: [a]\n";
  dir_.write("same.yaml", fixed);
  r = run_tasksync("sweep " + same + " --out " + out.string());
  ASSERT_EQ(r.status, 0) << r.output;

  const std::string edited = "scenario: short.yaml\nvary: {sync.Ks: [5, 7]}\nmetrics: [a]\n";
  dir_.write("same.yaml", edited);
  const auto before = tree_listing(out);
  r = run_tasksync("sweep " + same + " --out " + out.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find((out / "plan.json").string() + ": holds the campaign " + same + " with contents of sha256 " +
                          sha256_hex(fixed).substr(0, 12) + ", and " + same + " now has sha256 " +
                          sha256_hex(edited).substr(0, 12)),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("compared by sha256, not by path"), std::string::npos) << r.output;
  EXPECT_EQ(tree_listing(out), before);
}

// A damaged database (truncated, garbage, another schema, a row for no point) is refused naming
// the file and the fix, and --collect rebuilds it from the point.json files: the same rows.
TEST_F(Sweep, DamagedDatabaseIsNamedWithItsFixAndCollectRebuildsIt) {
  ASSERT_EQ(sweep().status, 0);
  const auto rows = query(db(), "SELECT * FROM runs ORDER BY point");
  ASSERT_EQ(rows.size(), 8u);
  const std::string csv = file_bytes(out_ / "results.csv");
  const std::vector<std::tuple<std::string, std::function<void()>, std::string>> damages{
      {"truncated", [&] { std::filesystem::resize_file(db(), std::filesystem::file_size(db()) / 2); },
       "damaged: SQLite: database disk image is malformed"},
      {"garbage",
       [&] {
         std::mt19937 random(27);
         std::string junk(20000, '\0');
         for (char& c : junk) c = static_cast<char>(random());
         std::ofstream(db(), std::ios::binary | std::ios::trunc) << junk;
       },
       "damaged: SQLite: file is not a database"},
      {"wrong schema", [&] { modify(db(), "ALTER TABLE runs DROP COLUMN lambda2"); },
       "damaged: table runs: expected the columns run_id, point, sync_Ks, sync_d, repeat, sets, status, error, "
       "wall_seconds, lambda2, sync_settle_time, max_pairs_sync_error_rms, mean_agents_tracking_error_final, got "
       "run_id, point, sync_Ks, sync_d, repeat, sets, status, error, wall_seconds, sync_settle_time,"},
      {"a row for no point",
       [&] { modify(db(), "INSERT INTO runs (run_id, point, status) VALUES ('00000000deadbeef', 8, 'ok')"); },
       "damaged: table runs: a row for run id '00000000deadbeef', which is no point of " + (out_ / "plan.json").string() +
           " and has no " + (out_ / "runs" / "00000000deadbeef" / "point.json").string()},
  };
  for (const auto& [kind, damage, message] : damages) {
    damage();
    const auto before = tree_listing(out_);
    auto r = sweep();
    EXPECT_EQ(r.status, 2) << kind << ": " << r.output;
    EXPECT_NE(r.output.find(db().string() + ": " + message), std::string::npos) << kind << ": " << r.output;
    EXPECT_NE(r.output.find("rebuild it from them with `tasksync sweep --collect " + out_.string() + "`"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(tree_listing(out_), before) << kind;

    r = run_tasksync("sweep --collect " + out_.string());
    ASSERT_EQ(r.status, 0) << kind << ": " << r.output;
    EXPECT_NE(r.output.find("kept as " + db().string() + ".damaged"), std::string::npos) << r.output;
    EXPECT_EQ(query(db(), "SELECT * FROM runs ORDER BY point"), rows) << kind;
    EXPECT_EQ(file_bytes(out_ / "results.csv"), csv) << kind;
    EXPECT_EQ(query(db(), "PRAGMA integrity_check"), (std::vector<std::vector<std::string>>{{"ok"}}));
    EXPECT_EQ(sweep().status, 0) << kind;  // and the sweep takes it again
  }
}

// Every point's outputs are those of `tasksync sim` of the scenario with the point's --set list,
// byte for byte; its lambda2 is `check --json`'s.
TEST_F(Sweep, EveryPointReproducesWithSimOfItsResolvedScenario) {
  ASSERT_EQ(sweep().status, 0);
  const auto rows = query(db(), "SELECT run_id, sets, sync_settle_time FROM runs WHERE status = 'ok'");
  ASSERT_EQ(rows.size(), 4u);
  const std::string scenario = (dir_.path() / "short.yaml").string();
  for (const auto& row : rows) {
    std::string sets;
    for (const std::string s : nlohmann::json::parse(row[1])) sets += " --set '" + s + "'";
    const std::filesystem::path again = dir_.path() / ("sim-" + row[0]);
    const auto r = run_tasksync("sim " + scenario + sets + " --out " + again.string());
    ASSERT_EQ(r.status, 0) << r.output;
    const std::filesystem::path point = out_ / "runs" / row[0];
    EXPECT_EQ(file_bytes(point / "timeseries.csv"), file_bytes(again / "timeseries.csv")) << row[0];
    EXPECT_EQ(file_bytes(point / "links.csv"), file_bytes(again / "links.csv")) << row[0];
    nlohmann::json a = test::read_json(point / "summary.json"), b = test::read_json(again / "summary.json");
    a.erase("wall_seconds");
    b.erase("wall_seconds");
    EXPECT_EQ(a, b) << row[0];
    const std::string where = " FROM runs WHERE run_id = '" + row[0] + "'";
    // The stored metrics are the summary's.
    const double worst_rms = [&] {
      double m = 0;
      for (const auto& p : b["pairs"]) m = std::max(m, p["sync_error_rms"].get<double>());
      return m;
    }();
    EXPECT_EQ(query_real(db(), "SELECT max_pairs_sync_error_rms" + where), worst_rms);
    EXPECT_EQ(row[2] == "NULL", b["sync_settle_time"].is_null());
    const auto check = run_tasksync("check " + scenario + sets + " --json");
    ASSERT_EQ(check.status, 0) << check.output;
    EXPECT_EQ(query_real(db(), "SELECT lambda2" + where), nlohmann::json::parse(check.output)["lambda2"].get<double>());
  }
}

// Ctrl-C: no point is launched after it, the running one finishes and is recorded, the database
// is whole, and the same command completes the campaign.
TEST_F(Sweep, InterruptedSweepLeavesAConsistentDatabaseAndResumes) {
  dir_.write("short.yaml", "extends: " + scenario_path("paper-sim-delay25.yaml") + "\nduration: 6.0\n");
  const std::string log = (dir_.path() / "sweep.log").string();
  std::vector<std::string> argv{TASKSYNC_BIN, "sweep", campaign_, "--out", out_.string(), "--jobs", "1"};
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, TASKSYNC_BIN, &files, nullptr, args.data(), environ), 0);
  posix_spawn_file_actions_destroy(&files);
  // Interrupt once the first point is in and the second is running.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(5);
  while (point_files(out_) < 1 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_GE(point_files(out_), 1u);
  kill(pid, SIGINT);
  int raw = 0;
  waitpid(pid, &raw, 0);
  EXPECT_TRUE(WIFEXITED(raw) && WEXITSTATUS(raw) == 1) << file_bytes(log);
  EXPECT_EQ(query(db(), "PRAGMA integrity_check"), (std::vector<std::vector<std::string>>{{"ok"}}));
  const size_t recorded = std::stoul(query(db(), "SELECT count(*) FROM runs")[0][0]);
  EXPECT_EQ(recorded, point_files(out_));  // the point running at the signal finished and is in
  EXPECT_LT(recorded, 8u);

  const auto r = sweep();
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find(std::to_string(recorded) + " recorded"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::to_string(8 - recorded) + " to run"), std::string::npos) << r.output;
  EXPECT_EQ(query(db(), "SELECT count(*) FROM runs")[0][0], "8");
  EXPECT_EQ(query(db(), "PRAGMA integrity_check"), (std::vector<std::vector<std::string>>{{"ok"}}));
}

TEST_F(Sweep, CollectImportsPointsRunByHand) {
  ASSERT_EQ(sweep().status, 0);
  const std::string run_id = query(db(), "SELECT run_id FROM runs WHERE point = 0")[0][0];
  std::filesystem::remove(out_ / "runs" / run_id / "point.json");
  auto r = run_tasksync("sweep --collect " + out_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_EQ(query(db(), "SELECT count(*) FROM runs")[0][0], "7");
  r = run_tasksync("sweep --point " + run_id + " " + out_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  r = run_tasksync("sweep --collect " + out_.string());
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("8 points recorded"), std::string::npos) << r.output;
  EXPECT_EQ(query(db(), "SELECT status FROM runs WHERE point = 0")[0][0], "ok");
  EXPECT_EQ(run_tasksync("sweep --point 0123456789abcdef " + out_.string()).status, 2);
}

}  // namespace
}  // namespace tasksync
