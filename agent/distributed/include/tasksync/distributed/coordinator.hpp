#pragma once
// `tasksync coordinator SCENARIO --out DIR`: waits for every agent, starts the run, aligns their
// telemetry by step index into the run's metrics and files, and stops the run.

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tasksync/distributed/introspection.hpp"
#include "tasksync/distributed/clock_sync.hpp"
#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/distributed/operator_console.hpp"
#include "tasksync/distributed/process_options.hpp"
#include "tasksync/distributed/telemetry_intake.hpp"
#include "tasksync/runtime/run_recorder.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/transport/transport.hpp"

namespace tasksync {

/// The run-control messages the coordinator waits on before START: READY from each agent, or
/// RUNNING from an agent of a group that runs already.
class ReadySink final : public transport::Sink {
 public:
  ReadySink(const Scenario& scenario, const std::string& run_id, bool realtime);
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override;
  /// The ids of the agents not ready, comma separated; empty when all are.
  std::string missing() const;
  /// When each agent's READY was taken, in scenario order [steady clock]; unset while not.
  const std::vector<std::optional<std::chrono::steady_clock::time_point>>& ready_at() const { return ready_at_; }

  wire::ControlValidator validator;  ///< also checks the clock probe's replies
  /// An agent says the group runs already: this coordinator was restarted and resumes.
  bool running = false;
  std::int64_t running_start_wall_ns = 0;  ///< the START that agent saw [ns, CLOCK_REALTIME]

 private:
  const Scenario& s_;
  std::vector<std::optional<std::chrono::steady_clock::time_point>> ready_at_;
};

/// One run as the coordinator sees it, in phases over any transport: wait for the agents (or
/// find the group running and resume), probe their clocks and START, collect the telemetry, STOP,
/// write summary.json.
class Coordinator {
 public:
  using SteadyClock = std::chrono::steady_clock;
  /// Runs the process's pending events (signals, the status server), and those that come within
  /// the time given (zero: only the pending ones); true once interrupted.
  using Poll = std::function<bool(std::chrono::milliseconds)>;

  /// Everything passed must outlive the coordinator. `progress`: a progress line on stderr.
  /// `announce`: each phase change (Announcement::state: running, done), for `tasksync ps`.
  Coordinator(const Scenario& scenario, const ProcessOptions& options, transport::Transport& net,
              RunRecorder& recorder, Poll poll, bool progress, Announce announce = [](const char*) {});

  /// Every phase, then summary.json (also when a phase failed, and when the transport could not
  /// send a clock probe, START or STOP: the run failed, its error names it). `wall_start`: when
  /// the process started (summary.json's wall_seconds). @return exit status: 0 done; 1 failed
  /// or interrupted.
  int run(SteadyClock::time_point wall_start);

  const TelemetryIntake& telemetry() const { return telemetry_; }
  /// Receives every recorded step (all agents, scenario order) after the recorder: the live view.
  void set_step_observer(StepAligner::Record observer) { step_observer_ = std::move(observer); }
  /// "waiting" (for the agents), "running" (START sent, or resumed), then the run's status as
  /// STOP said it: "ok", "failed" or "incomplete".
  const std::string& run_state() const { return run_state_; }
  /// One text frame from the live page's WebSocket (the StatusServer's callback, on this thread):
  /// parsed and checked, then published to the operator's leader (docs/operator.md), at most at
  /// its rate: the newest of a burst goes out once the rate allows. Ignored
  /// without an operator, while replaying a trace, and outside the collect phase.
  void on_operator_frame(std::string_view frame);

 private:
  void wait_for_agents();
  /// When the agents' READYs came, on stderr: the discovery time of the group.
  void report_discovery() const;
  double seconds_since_start(SteadyClock::time_point t) const;
  void start();
  void collect();
  /// The failure that agents `lost` (scenario indices) never sent their final report.
  std::string describe_lost(const std::vector<int>& lost) const;
  void stop();
  int summarize(SteadyClock::time_point wall_start);
  void publish_control(wire::RunControlMsg::Kind kind, std::int64_t start_wall_ns, const std::string& reason);
  void poll(std::chrono::milliseconds within = std::chrono::milliseconds(0)) {
    interrupted_ = poll_(within) || interrupted_;
  }
  /// Scenario time now as this coordinator knows it [s]: the wall clock since START in real time,
  /// the newest step recorded under the virtual clock.
  double scenario_time() const;
  /// Feeds operator.script's frames that are due by scenario_time().
  void feed_operator_script();
  /// The console's pending command, if the rate allows it now, to the leader.
  void publish_operator_command();

  const Scenario& s_;
  const ProcessOptions& options_;
  transport::Transport& net_;
  RunRecorder& recorder_;
  Poll poll_;
  Announce announce_;
  bool progress_, realtime_;
  ReadySink ready_;
  TelemetryIntake telemetry_;
  bool interrupted_ = false, resumed_ = false, probed_ = false;
  std::string failure_;  ///< why the run failed; empty while it has not
  std::string status_;      ///< "ok", "failed" or "incomplete", as STOP said
  std::string run_state_ = "waiting";
  StepAligner::Record step_observer_;
  std::vector<ClockEstimate> clocks_;
  OperatorConsole console_;
  bool collecting_ = false;
  std::size_t script_next_ = 0;
  std::int64_t start_wall_ns_ = 0;
  SteadyClock::time_point wall_start_;  ///< when this process started
};

/// Runs the coordinator of `scenario` (options' file with its overrides, loaded).
/// @return exit status: 0 done; 1 the run failed or was interrupted (summary.json still written,
///         "status" "failed" or "incomplete"). @throws ConfigError on bad input.
int run_coordinator(const Scenario& scenario, const ProcessOptions& options, const std::filesystem::path& out_dir);

}  // namespace tasksync
