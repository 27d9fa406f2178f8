#pragma once
// A campaign file (docs/campaigns.md): a scenario, the `--set` keys to vary (a grid, with zipped
// groups), how many seeded repeats, sim or run, and the summary.json metrics to keep. Expanded
// into points, each one resolved scenario with a run id.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace tasksync::campaign {

enum class Mode { kSim, kRun };  ///< `tasksync sim` in-process, or `tasksync run --clock virtual`

/// One axis of the grid: a single key with its values, or a zipped group of keys whose i-th
/// values go together. A value is YAML text as `--set` takes it; empty means "leave unset".
struct Axis {
  std::vector<std::string> keys;
  std::vector<std::vector<std::string>> values;  ///< [entry][key]
};

/// A metric kept per point: a dotted path into summary.json, or min/max/mean of a field over
/// the members of a list or map (`max(pairs.sync_error_rms_after_5s)`).
struct Metric {
  std::string expression;  ///< as written in the campaign file
  std::string column;      ///< its column in the database: the expression with non-alphanumerics as '_'
};

struct Campaign {
  std::filesystem::path file;      ///< the campaign file as given
  std::string text;                ///< its bytes (stored in the database, hashed for the DIR check)
  std::filesystem::path scenario;  ///< absolute, resolved against the campaign file's directory
  Mode mode = Mode::kSim;
  int repeat = 1;
  std::vector<Axis> axes;
  std::vector<Metric> metrics;

  /// The varied keys in axis order, one database column each.
  std::vector<std::string> varied_keys() const;
};

/// One point of the campaign: its `--set` list (varied keys, then the repeat's seeds) and id.
struct Point {
  int index = 0;
  std::string run_id;
  std::vector<std::string> sets;                              ///< `key=value`, in order
  std::vector<std::pair<std::string, std::string>> varied;    ///< key, value text ("" = unset)
  int repeat = 0;
};

/// The most points a campaign may have, grid points times repeats: the planner loads every
/// point's scenario (3-7 ms each for the shipped ones) and plan.json lists every one (200-250
/// bytes each), so 100 000 points plan in 5-12 minutes into some 25 MB.
inline constexpr std::uint64_t kMaxPoints = 100000;

/// The campaign's point count, the product of its axes' sizes and the repeats, in 64 bits with
/// overflow checks. @throws ConfigError naming the file, the count and kMaxPoints when above it.
std::uint64_t point_count(const Campaign& campaign);

/// Parses and validates a campaign file. @throws ConfigError naming the file and the key.
Campaign load_campaign(const std::filesystem::path& file);

/// Every point, grid order (the first axis slowest, repeats fastest). A point whose scenario
/// `load_scenario` rejects still gets a run id (from its `--set` list) and fails when run.
/// @throws ConfigError when there are more than kMaxPoints (point_count), before any is made, or
/// when two points resolve to the same scenario (a varied key with no effect).
std::vector<Point> expand_points(const Campaign& campaign);

/// The run id of a point whose scenario does not load: sha256 of the scenario path, the `--set`
/// list and the tasksync version, 16 hex digits (valid points use derive_run_id).
std::string invalid_point_run_id(const std::filesystem::path& scenario, const std::vector<std::string>& sets);

/// The metric's value in a summary.json: a number, a string, or null when absent or null.
nlohmann::json evaluate_metric(const Metric& metric, const nlohmann::json& summary);

/// A database column name for a key or expression: non-alphanumerics become '_'.
std::string column_name(const std::string& text);

const char* to_string(Mode mode);

}  // namespace tasksync::campaign
