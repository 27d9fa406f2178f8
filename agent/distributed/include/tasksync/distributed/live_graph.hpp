#pragma once
// The graph of links in use during a run, as the coordinator sees it from the weights in the
// telemetry (docs/reliability.md): a link is in use while its receiver gives it a weight above 0.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

class LiveGraph {
 public:
  /// Changes kept in summary.json (all are counted).
  static constexpr long kMaxChanges = 256;

  explicit LiveGraph(const Scenario& scenario);

  /// Link `link` (scenario order) had a weight above 0 (`live`) or not at control time `t` [s].
  /// A change is kept with whether the links in use still form a strongly connected, balanced
  /// graph. @return the warning to print when a kept change leaves it not strongly connected.
  std::optional<std::string> observe(int link, bool live, double t);

  /// summary.json's `live_graph`: `changes`, `changes_total` and `links_down_at_end`.
  nlohmann::json to_json() const;

 private:
  const Scenario& s_;
  /// Per link: -1 not yet in use (run start), 1 in use, 0 dropped.
  std::vector<int> state_;
  nlohmann::json changes_ = nlohmann::json::array();
  long changes_total_ = 0;
};

}  // namespace tasksync
