#pragma once
// DIR/plan.json, the contract between a sweep and the processes that run its points (the local
// executor's children, or Slurm array tasks): the campaign's identity and every point's run id,
// `--set` list, varied values and repeat. docs/campaigns.md#the-campaign-directory.

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "tasksync/campaign/campaign.hpp"

namespace tasksync::campaign {

struct Plan {
  std::string campaign_file;    ///< as given to `tasksync sweep`
  std::string campaign_text;    ///< the file's bytes
  std::string campaign_sha256;  ///< sha256 of campaign_text: what ties a DIR to one campaign
  std::filesystem::path scenario;
  Mode mode = Mode::kSim;
  std::vector<std::string> varied_keys;
  std::vector<Metric> metrics;
  std::vector<Point> points;

  const Point* find(const std::string& run_id) const;
};

Plan make_plan(const Campaign& campaign, std::vector<Point> points);

std::filesystem::path plan_file(const std::filesystem::path& dir);
std::filesystem::path run_dir(const std::filesystem::path& dir, const std::string& run_id);
std::filesystem::path point_file(const std::filesystem::path& dir, const std::string& run_id);

/// Writes DIR/plan.json atomically (a temporary file, then rename).
void write_plan(const std::filesystem::path& dir, const Plan& plan);
/// @throws ConfigError when DIR/plan.json is missing or malformed.
Plan read_plan(const std::filesystem::path& dir);

/// @throws ConfigError when `where` (a DIR's plan.json or database), which holds the campaign
/// `held_file` whose text had sha256 `held_sha256`, is not `plan`'s: a campaign directory belongs
/// to the contents of one campaign file, compared by sha256 (an edited file is another campaign).
void check_same_campaign(const std::filesystem::path& where, const std::string& held_file,
                         const std::string& held_sha256, const Plan& plan);

/// Writes `text` to `file` atomically: readers see the old file or the whole new one.
void write_atomically(const std::filesystem::path& file, const std::string& text);

/// `tasksync sweep --point RUN_ID DIR`: runs one point of DIR/plan.json into DIR/runs/RUN_ID/
/// (sim in this process; run: `self_exe run ... --clock virtual`) and last writes point.json
/// {run_id, status ok|failed, error, wall_seconds, lambda2, metrics} atomically. A scenario that
/// does not load, a failed run or a crash of `tasksync run` is a failed point, not an error.
/// @throws ConfigError when the plan has no such point.
void run_point(const std::filesystem::path& dir, const std::string& run_id, const std::string& self_exe);

}  // namespace tasksync::campaign
