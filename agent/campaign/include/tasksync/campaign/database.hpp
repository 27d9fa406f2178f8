#pragma once
// DIR/campaign.sqlite: table `campaign` (one row: the file, its sha256, the tasksync version, git
// revision, host, creation time) and table `runs` (one row per finished point). The only file
// that includes <sqlite3.h>. Every change is one transaction, so an interrupted sweep leaves the
// database as it was before the change or after it. Schema: docs/campaigns.md#the-database.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasksync/campaign/plan.hpp"
#include "tasksync/scenario/config_node.hpp"

struct sqlite3;

namespace tasksync::campaign {

/// DIR/campaign.sqlite is not a whole database of the campaign: truncated or overwritten (SQLite
/// finds it corrupt or not a database), other tables or columns, or a row for a point that
/// exists neither in DIR/plan.json nor as DIR/runs/<id>/point.json. Nothing is lost: the
/// database only indexes the point.json files, and `tasksync sweep --collect DIR` rebuilds it.
class DamagedDatabase : public ConfigError {
 public:
  DamagedDatabase(const std::filesystem::path& file, const std::string& reason);
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

class CampaignDatabase {
 public:
  /// Opens DIR/campaign.sqlite for `plan`'s campaign, creating it with its tables and campaign
  /// row when missing. An existing file is checked before anything is written, and a refusal
  /// leaves it as it was. @throws ConfigError when it holds another campaign; DamagedDatabase.
  CampaignDatabase(const std::filesystem::path& file, const Plan& plan);
  ~CampaignDatabase();
  CampaignDatabase(const CampaignDatabase&) = delete;
  CampaignDatabase& operator=(const CampaignDatabase&) = delete;

  /// Inserts or replaces the rows of these points from their point.json contents, and deletes
  /// the rows of `gone` (points whose point.json has disappeared), in one transaction.
  void import(const std::vector<std::pair<const Point*, nlohmann::json>>& finished,
              const std::vector<std::string>& gone = {});
  /// run_id -> status of every row.
  std::map<std::string, std::string> statuses() const;
  /// Every row of `runs` in point order, as CSV with a header line, written atomically.
  void export_csv(const std::filesystem::path& file) const;

 private:
  void exec(const std::string& sql) const;
  /// Refuses an existing file that is not a whole database of the plan's campaign.
  void check_existing() const;
  sqlite3* db_ = nullptr;
  const Plan& plan_;
  std::filesystem::path file_;
};

}  // namespace tasksync::campaign
