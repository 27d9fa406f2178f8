#pragma once
// The frames of the coordinator's live view over WebSocket (`GET /live`, docs/live-view.md): one
// `hello` with the scene, then compact `state` frames of recorded steps, at most one per
// kFramePeriod, and a `run` frame when the run's state changes.

#include <chrono>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "tasksync/runtime/agent_node.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {

class LiveStream {
 public:
  using SteadyClock = std::chrono::steady_clock;
  /// Shortest time between state frames: telemetry arrives in batches of 20 steps (20 ms at
  /// dt = 1 ms), so a period below 20 ms sends one frame per batch, 50 Hz.
  static constexpr auto kFramePeriod = std::chrono::milliseconds(16);

  explicit LiveStream(const Scenario& scenario);

  /// {"type":"hello", ...live_scene(scenario)}
  const std::string& hello() const { return hello_; }
  /// The state frame of one recorded step (every agent, scenario order) into `frame`, unless the
  /// last one was encoded less than kFramePeriod before `now`. @return whether it encoded.
  bool encode_due(std::span<const StepTelemetry> step, const std::string& run_state, SteadyClock::time_point now,
                  std::string& frame);
  /// {"type":"state","t","step","run","q":[[..]],"x":[[..]],"xd":[[..]],"e":[..],"d":[..],"w":[..]}:
  /// per agent (null for a step the agent never sent) its joints, X and X_d; per neighbour pair
  /// (hello's "pairs") |X_b - X_a|; per link (hello's "links") the receiver's T^ (null: a gap)
  /// and edge weight. Numbers with 5 significant digits.
  void encode(std::span<const StepTelemetry> step, const std::string& run_state, std::string& frame) const;
  /// {"type":"run","state": run_state}
  static std::string run_frame(const std::string& run_state);

 private:
  /// ,"key":[per link (scenario order): the receiver's value in `member`]
  void put_per_link(std::string& out, const char* key, std::span<const StepTelemetry> step,
                    VecLinks StepTelemetry::*member) const;

  std::string hello_;
  std::vector<std::pair<int, int>> pairs_;  ///< neighbour pairs, scenario indices
  /// Per link (scenario order): its receiver and its slot in the receiver's StepTelemetry.
  std::vector<std::pair<int, int>> link_slots_;
  SteadyClock::time_point last_{};
};

}  // namespace tasksync
