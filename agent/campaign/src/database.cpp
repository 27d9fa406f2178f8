#include "tasksync/campaign/database.hpp"

#include <sqlite3.h>
#include <unistd.h>

#include <cmath>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "tasksync/scenario/config_node.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync::campaign {

namespace {

std::string quoted(const std::string& identifier) { return "\"" + identifier + "\""; }

/// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db) + " in: " + sql);
    }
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
    if (rc != SQLITE_DONE) throw std::runtime_error(std::string("sqlite: ") + sqlite3_errmsg(db_));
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
  sqlite3_stmt* stmt_ = nullptr;
};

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

void CampaignDatabase::exec(const std::string& sql) const {
  char* message = nullptr;
  if (sqlite3_exec(db_, sql.c_str(), nullptr, nullptr, &message) != SQLITE_OK) {
    const std::string what = message ? message : "unknown error";
    sqlite3_free(message);
    throw std::runtime_error(file_.string() + ": sqlite: " + what);
  }
}

CampaignDatabase::CampaignDatabase(const std::filesystem::path& file, const Plan& plan) : plan_(plan), file_(file) {
  if (sqlite3_open(file.c_str(), &db_) != SQLITE_OK) {
    const std::string what = sqlite3_errmsg(db_);
    sqlite3_close(db_);
    throw std::runtime_error(file.string() + ": cannot open the database: " + what);
  }
  sqlite3_busy_timeout(db_, 10000);  // a concurrent `--collect` waits rather than fails
  exec("BEGIN IMMEDIATE");
  try {
    exec("CREATE TABLE IF NOT EXISTS campaign (campaign_file TEXT, campaign_text TEXT, campaign_sha256 TEXT, "
         "tasksync_version TEXT, git_revision TEXT, host TEXT, created TEXT)");
    Statement existing(db_, "SELECT campaign_sha256, campaign_file FROM campaign");
    if (existing.step()) {
      if (existing.text(0) != plan.campaign_sha256) {
        throw ConfigError(file.string() + ": holds the campaign " + existing.text(1) + " (sha256 " +
                          existing.text(0).substr(0, 12) + "), not " + plan.campaign_file + " (sha256 " +
                          plan.campaign_sha256.substr(0, 12) + "): expected another --out directory");
      }
    } else {
      Statement insert(db_, "INSERT INTO campaign VALUES (?, ?, ?, ?, ?, ?, ?)");
      const std::vector<std::string> values{plan.campaign_file, plan.campaign_text, plan.campaign_sha256,
                                            build_info().version, git_revision(), host_name(), utc_now()};
      for (size_t i = 0; i < values.size(); ++i) insert.bind_text(static_cast<int>(i) + 1, values[i]);
      insert.step();
    }
    std::string columns = "run_id TEXT PRIMARY KEY, point INTEGER";
    for (const std::string& key : plan.varied_keys) columns += ", " + quoted(column_name(key));
    columns += ", \"repeat\" INTEGER, sets TEXT, status TEXT, error TEXT, wall_seconds REAL, lambda2 REAL";
    for (const Metric& m : plan.metrics) columns += ", " + quoted(m.column);
    exec("CREATE TABLE IF NOT EXISTS runs (" + columns + ")");
    exec("COMMIT");
  } catch (...) {
    exec("ROLLBACK");
    sqlite3_close(db_);
    throw;
  }
}

CampaignDatabase::~CampaignDatabase() { sqlite3_close(db_); }

void CampaignDatabase::import(const std::vector<std::pair<const Point*, nlohmann::json>>& finished,
                              const std::vector<std::string>& gone) {
  if (finished.empty() && gone.empty()) return;
  const size_t columns = 8 + plan_.varied_keys.size() + plan_.metrics.size();
  std::string placeholders = "?";
  for (size_t i = 1; i < columns; ++i) placeholders += ", ?";
  exec("BEGIN IMMEDIATE");
  try {
    Statement insert(db_, "INSERT OR REPLACE INTO runs VALUES (" + placeholders + ")");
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
    Statement remove(db_, "DELETE FROM runs WHERE run_id = ?");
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
  Statement select(db_, "SELECT run_id, status FROM runs");
  while (select.step()) out[select.text(0)] = select.text(1);
  return out;
}

void CampaignDatabase::export_csv(const std::filesystem::path& file) const {
  Statement select(db_, "SELECT * FROM runs ORDER BY point");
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
