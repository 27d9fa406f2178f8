#pragma once
// The sync metrics of a run, computed online in bounded memory, and summary.json built from them
// (field names and meanings: DESIGN.md, "Contract the user sees").

#include <nlohmann/json.hpp>

#include <span>
#include <string>
#include <vector>

#include "tasksync/runtime/link_result.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

/// What the metrics need of one agent at one control step.
struct AgentSample {
  VecX x;          ///< end-effector X [m]
  VecX xd;         ///< the Xd its controller tracked [m]: the nominal one, or the operator's (leader)
  VecQ q;          ///< joints [rad]
  double det_jjt;  ///< det(J J^T)
  /// False for a step the agent's telemetry never reached the coordinator (the agent was down):
  /// the metrics skip it, and count it in `missing_steps`.
  bool present = true;
};

class RunMetrics {
 public:
  /// Threshold on every pair's |X_b - X_a| for sync_settle_time [m].
  static constexpr double kSettleThreshold = 1e-2;

  explicit RunMetrics(const Scenario& scenario);

  /// Every agent's sample at control time t (in scenario order) with the desired X_d(t).
  void record_step(double t, std::span<const AgentSample> agents);
  /// The receiver's account of link `link` (index into Scenario::links).
  void set_link_result(int link, const LinkResult& result) { links_[link] = result; }
  /// Per link (scenario order): what its receiver reported; defaults while none did.
  const std::vector<LinkResult>& link_results() const { return links_; }

  /// Largest |X_b - X_a| over the neighbour pairs at the last recorded step [m].
  double worst_sync_error() const { return worst_sync_error_; }
  /// The live view (`/status`, `/metrics`): the last step's value per pair and per agent.
  struct PairNow {
    int a, b;       ///< agent ids
    double error;   ///< |X_b - X_a| [m]
  };
  std::vector<PairNow> pair_errors_now() const;
  /// Agent id and |X - X_d| [m] at the last recorded step.
  std::vector<std::pair<int, double>> tracking_errors_now() const;
  double last_time() const { return last_t_; }

  /// summary.json without the run-level keys the caller adds (mode, clock, wall_seconds, ...).
  nlohmann::json summary() const;

 private:
  struct AgentTrack {
    int id = 0;
    double tracking_final = 0, tracking_max_after_10 = -1, tracking_sq_after_5 = 0;
    long count_after_5 = 0;
    double det_initial = 0, det_final = 0;  // tracking_final doubles as the live value
    VecQ q_final;
    bool started = false;
    long missing_steps = 0;
  };
  struct PairTrack {
    int a = 0, b = 0;  ///< agent indices
    double sq_sum = 0, sq_sum_after_5 = 0, max_after_10 = -1, last = 0;
    long count = 0, count_after_5 = 0;
  };
  const Scenario& scenario_;
  std::vector<AgentTrack> agents_;
  std::vector<PairTrack> pairs_;
  std::vector<LinkResult> links_;
  double worst_sync_error_ = 0;
  double last_t_ = 0;
  bool settled_ = false;
  double settle_candidate_ = 0;
};

}  // namespace tasksync
