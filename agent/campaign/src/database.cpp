#include "tasksync/campaign/database.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <set>
#include <sstream>
#include <stdexcept>

#include "tasksync/scenario/config_node.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync::campaign {

namespace {

std::string quoted(const std::string& identifier) { return "\"" + identifier + "\""; }

/// SQLite's error `rc` on `file`: a file SQLite finds corrupt or not a database is damaged (the
/// user can rebuild it), anything else a failure.
[[noreturn]] void fail(sqlite3* db, int rc, const std::filesystem::path& file, const std::string& context) {
  const std::string what = std::string(sqlite3_errmsg(db)) + context;
  if (rc == SQLITE_CORRUPT || rc == SQLITE_NOTADB) throw DamagedDatabase(file, "SQLite: " + what);
  throw std::runtime_error(file.string() + ": sqlite: " + what);
}

/// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::filesystem::path& file, const std::string& sql) : db_(db), file_(file) {
    const int rc = sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr);
    if (rc != SQLITE_OK) fail(db, rc, file, " in: " + sql);
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;

  /// Binds a JSON value: numbers as INTEGER or REAL, strings as TEXT, null as NULL.
  void bind(int index, const nlohmann::json& value) {
    if (value.is_number_integer()) sqlite3_bind_int64(stmt_, index, value.get<std::int64_t>());
    else if (value.is_number()) sqlite3_bind_double(stmt_, index, value.get<double>());
    else if (value.is_boolean()) sqlite3_bind_int(stmt_, index, value.get<bool>() ? 1 : 0);
    else if (value.is_string()) bind_text(index, value.get<std::string>());
    else sqlite3_bind_null(stmt_, index);
  }
  void bind_text(int index, const std::string& text) {
    sqlite3_bind_text(stmt_, index, text.c_str(), static_cast<int>(text.size()), SQLITE_TRANSIENT);
  }
  /// @return true while rows come.
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc != SQLITE_DONE) fail(db_, rc, file_, "");
    return false;
  }
  void reset() {
    sqlite3_reset(stmt_);
    sqlite3_clear_bindings(stmt_);
  }
  int columns() const { return sqlite3_column_count(stmt_); }
  std::string name(int i) const { return sqlite3_column_name(stmt_, i); }
  std::string text(int i) const {
    const unsigned char* t = sqlite3_column_text(stmt_, i);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  /// The column as CSV: numbers in full precision, text quoted when it has to be, NULL empty.
  std::string csv(int i) const {
    switch (sqlite3_column_type(stmt_, i)) {
      case SQLITE_NULL: return "";
      case SQLITE_INTEGER: return std::to_string(sqlite3_column_int64(stmt_, i));
      case SQLITE_FLOAT: {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%.17g", sqlite3_column_double(stmt_, i));
        return buffer;
      }
      default: {
        const std::string t = text(i);
        if (t.find_first_of(",\"\n") == std::string::npos) return t;
        std::string out = "\"";
        for (const char ch : t) out += ch == '"' ? std::string("\"\"") : std::string(1, ch);
        return out + "\"";
      }
    }
  }

 private:
  sqlite3* db_;
  const std::filesystem::path& file_;
  sqlite3_stmt* stmt_ = nullptr;
};

/// The column names of `table`, in order; none when there is no such table.
std::vector<std::string> columns_of(sqlite3* db, const std::filesystem::path& file, const std::string& table) {
  Statement info(db, file, "PRAGMA table_info(" + quoted(table) + ")");
  std::vector<std::string> names;
  while (info.step()) names.push_back(info.text(1));
  return names;
}

long count(sqlite3* db, const std::filesystem::path& file, const std::string& table) {
  Statement select(db, file, "SELECT count(*) FROM " + table);
  select.step();
  return std::stol(select.text(0));
}

std::string joined(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

const std::vector<std::string> kCampaignColumns{"campaign_file", "campaign_text", "campaign_sha256", "tasksync_version",
                                                "git_revision",  "host",          "created"};  // TEXT each

/// "a TEXT, b, ...": a table's columns as CREATE TABLE takes them.
std::string column_definitions(const std::vector<std::pair<std::string, std::string>>& columns) {
  std::string out;
  for (const auto& [name, type] : columns) out += (out.empty() ? "" : ", ") + quoted(name) + (type.empty() ? "" : " " + type);
  return out;
}

/// The columns of `runs` for a plan, each with its type ("" when it has none).
std::vector<std::pair<std::string, std::string>> runs_columns(const Plan& plan) {
  std::vector<std::pair<std::string, std::string>> columns{{"run_id", "TEXT PRIMARY KEY"}, {"point", "INTEGER"}};
  for (const std::string& key : plan.varied_keys) columns.emplace_back(column_name(key), "");
  columns.insert(columns.end(), {{"repeat", "INTEGER"}, {"sets", "TEXT"}, {"status", "TEXT"}, {"error", "TEXT"},
                                 {"wall_seconds", "REAL"}, {"lambda2", "REAL"}});
  for (const Metric& m : plan.metrics) columns.emplace_back(m.column, "");
  return columns;
}

/// A varied value as stored: a number when its text is one, else the text, NULL when unset.
nlohmann::json varied_value(const std::string& text) {
  if (text.empty()) return nullptr;
  try {
    size_t used = 0;
    const long long integer = std::stoll(text, &used);
    if (used == text.size()) return integer;
    const double real = std::stod(text, &used);
    if (used == text.size() && std::isfinite(real)) return real;
  } catch (const std::exception&) {
  }
  return text;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char buffer[32];
  std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return buffer;
}

std::string host_name() {
  char buffer[256] = {};
  gethostname(buffer, sizeof buffer - 1);
  return buffer;
}

std::string git_revision() { return build_info().revision_label(); }

}  // namespace

DamagedDatabase::DamagedDatabase(const std::filesystem::path& file, const std::string& reason)
    : ConfigError(file.string() + ": damaged: " + reason + ". It only indexes the points' point.json files: " +
                  "rebuild it from them with `tasksync sweep --collect " +
                  (file.has_parent_path() ? file.parent_path().string() : ".") +
                  "`, which keeps this file as " + file.string() + ".damaged"),
      reason_(reason) {}

void CampaignDatabase::exec(const std::string& sql) const {
  const int rc = sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) fail(db_, rc, file_, "");
}

void CampaignDatabase::check_existing() const {
  Statement quick(db_, file_, "PRAGMA quick_check");
  if (quick.step() && quick.text(0) != "ok") throw DamagedDatabase(file_, "SQLite's quick_check: " + quick.text(0));
  if (count(db_, file_, "sqlite_master") == 0) return;  // an empty file: a sweep stopped before its first commit
  const std::vector<std::string> campaign = columns_of(db_, file_, "campaign");
  if (campaign != kCampaignColumns) {
    throw DamagedDatabase(file_, "table campaign: expected the columns " + joined(kCampaignColumns) + ", got " +
                                     joined(campaign));
  }
  const long rows = count(db_, file_, "campaign");
  if (rows != 1) throw DamagedDatabase(file_, "table campaign: expected one row, got " + std::to_string(rows));
  Statement row(db_, file_, "SELECT campaign_sha256, campaign_file FROM campaign");
  row.step();
  if (row.text(0).size() != 64) throw DamagedDatabase(file_, "table campaign: campaign_sha256 is '" + row.text(0) + "'");
  check_same_campaign(file_, row.text(1), row.text(0), plan_);
  std::vector<std::string> expected;
  for (const auto& [name, type] : runs_columns(plan_)) expected.push_back(name);
  const std::vector<std::string> runs = columns_of(db_, file_, "runs");
  if (runs != expected) {
    throw DamagedDatabase(file_, "table runs: expected the columns " + joined(expected) + ", got " + joined(runs));
  }
  // A row is a point of the plan, or of an earlier plan whose runs/<id>/point.json is still there.
  std::set<std::string> planned;
  for (const Point& p : plan_.points) planned.insert(p.run_id);
  const std::filesystem::path dir = file_.parent_path();
  Statement ids(db_, file_, "SELECT run_id FROM runs");
  while (ids.step()) {
    const std::string id = ids.text(0);
    if (!planned.count(id) && !std::filesystem::exists(point_file(dir, id))) {
      throw DamagedDatabase(file_, "table runs: a row for run id '" + id + "', which is no point of " +
                                       plan_file(dir).string() + " and has no " + point_file(dir, id).string());
    }
  }
}

CampaignDatabase::CampaignDatabase(const std::filesystem::path& file, const Plan& plan) : plan_(plan), file_(file) {
  // An existing file is opened as it is, never created anew, and checked before any write.
  const bool existing = std::filesystem::exists(file);
  const int flags = SQLITE_OPEN_READWRITE | (existing ? 0 : SQLITE_OPEN_CREATE);
  if (sqlite3_open_v2(file.c_str(), &db_, flags, nullptr) != SQLITE_OK) {
    const std::string what = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    throw std::runtime_error(file.string() + ": cannot open the database: " + what);
  }
  sqlite3_busy_timeout(db_, 10000);  // a concurrent `--collect` waits rather than fails
  try {
    exec("BEGIN IMMEDIATE");
    if (existing) check_existing();
    std::vector<std::pair<std::string, std::string>> campaign;
    for (const std::string& c : kCampaignColumns) campaign.emplace_back(c, "TEXT");
    exec("CREATE TABLE IF NOT EXISTS campaign (" + column_definitions(campaign) + ")");
    if (count(db_, file_, "campaign") == 0) {
      Statement insert(db_, file_, "INSERT INTO campaign VALUES (?, ?, ?, ?, ?, ?, ?)");
      const std::vector<std::string> values{plan.campaign_file, plan.campaign_text, plan.campaign_sha256,
                                            build_info().version, git_revision(), host_name(), utc_now()};
      for (size_t i = 0; i < values.size(); ++i) insert.bind_text(static_cast<int>(i) + 1, values[i]);
      insert.step();
    }
    exec("CREATE TABLE IF NOT EXISTS runs (" + column_definitions(runs_columns(plan)) + ")");
    exec("COMMIT");
  } catch (...) {
    sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);  // none may be open: BEGIN itself failed
    sqlite3_close(db_);
    throw;
  }
}

CampaignDatabase::~CampaignDatabase() { sqlite3_close(db_); }

void CampaignDatabase::import(const std::vector<std::pair<const Point*, nlohmann::json>>& finished,
                              const std::vector<std::string>& gone) {
  if (finished.empty() && gone.empty()) return;
  const size_t columns = runs_columns(plan_).size();
  std::string placeholders = "?";
  for (size_t i = 1; i < columns; ++i) placeholders += ", ?";
  exec("BEGIN IMMEDIATE");
  try {
    Statement insert(db_, file_, "INSERT OR REPLACE INTO runs VALUES (" + placeholders + ")");
    for (const auto& [point, result] : finished) {
      int c = 1;
      insert.bind_text(c++, point->run_id);
      insert.bind(c++, point->index);
      for (const auto& [key, value] : point->varied) insert.bind(c++, varied_value(value));
      insert.bind(c++, point->repeat);
      insert.bind_text(c++, nlohmann::json(point->sets).dump());
      insert.bind(c++, result.value("status", "failed"));
      insert.bind(c++, result.value("error", nlohmann::json()));
      insert.bind(c++, result.value("wall_seconds", nlohmann::json()));
      insert.bind(c++, result.value("lambda2", nlohmann::json()));
      const nlohmann::json metrics = result.value("metrics", nlohmann::json::object());
      for (const Metric& m : plan_.metrics) insert.bind(c++, metrics.value(m.column, nlohmann::json()));
      insert.step();
      insert.reset();
    }
    Statement remove(db_, file_, "DELETE FROM runs WHERE run_id = ?");
    for (const std::string& run_id : gone) {
      remove.bind_text(1, run_id);
      remove.step();
      remove.reset();
    }
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    throw;
  }
}

std::map<std::string, std::string> CampaignDatabase::statuses() const {
  std::map<std::string, std::string> out;
  Statement select(db_, file_, "SELECT run_id, status FROM runs");
  while (select.step()) out[select.text(0)] = select.text(1);
  return out;
}

void CampaignDatabase::export_csv(const std::filesystem::path& file) const {
  Statement select(db_, file_, "SELECT * FROM runs ORDER BY point");
  std::ostringstream csv;
  for (int i = 0; i < select.columns(); ++i) csv << (i ? "," : "") << select.name(i);
  csv << "\n";
  while (select.step()) {
    for (int i = 0; i < select.columns(); ++i) csv << (i ? "," : "") << select.csv(i);
    csv << "\n";
  }
  write_atomically(file, csv.str());
}

}  // namespace tasksync::campaign
