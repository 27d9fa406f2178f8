#pragma once
// `tasksync agent SCENARIO --id I`: one agent (plant + controller + receive path) as a process,
// exchanging r_i over the transport and reporting to the coordinator (docs/architecture.md).
// AgentProcess is that process over any transport::Transport: Cyclone DDS in `tasksync agent`,
// the in-memory bus in unit tests. run() goes through its phases in order:
//   await_start  discovery, READY, clock probes, until START
//   enter        start with the group or (re)join it; RUNNING; real-time set-up
//   run_steps    the control steps (virtual clock: each waits for the samples it needs)
//   drain        the neighbours' last samples, so the link counts are complete
//   send_report  the final AgentReportMsg to the coordinator
//   linger       until STOP, so reliable data is delivered before the process leaves

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/distributed/introspection.hpp"
#include "tasksync/distributed/process_options.hpp"
#include "tasksync/netem/delay_statistics.hpp"
#include "tasksync/runtime/agent_node.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/transport/transport.hpp"

namespace tasksync {

/// What the process asks of its surroundings; the defaults suit a unit test.
struct AgentProcessHooks {
  /// True once SIGINT / SIGTERM asked the process to stop; called often (it may also run the
  /// caller's event loop).
  std::function<bool()> interrupted = [] { return false; };
  /// Real-time clock, before the first step: SCHED_FIFO and locked memory; returns whether the
  /// scheduler was granted.
  std::function<bool()> enter_realtime = [] { return false; };
  /// Each phase change (Announcement::state: ready, running, done), for `tasksync ps`.
  Announce announce = [](const char*) {};
  /// Each step's output as it is formed, before it is sent; empty: none (the ROS 2 mirror).
  std::function<void(const OutputSample&)> mirror_output;
};

class AgentProcess {
 public:
  /// @param index the agent's position in scenario.agents
  /// @param net subscribed to the outputs of the agent's in-neighbours in the order of its links
  ///        (CommunicationGraph::incoming); the scenario and the transport outlive the process.
  AgentProcess(const Scenario& scenario, const ProcessOptions& options, int index, transport::Transport& net,
               AgentProcessHooks hooks = {});
  ~AgentProcess();
  AgentProcess(const AgentProcess&) = delete;
  AgentProcess& operator=(const AgentProcess&) = delete;

  /// Every phase in order. @return exit status: 0 done, 1 failed (the report says why).
  int run();

  /// Until START (true), or a failure, a signal or STOP before it (false).
  bool await_start();
  /// Whether this agent starts at step 0 or joins a running group (real-time clock only: the
  /// virtual clock refuses); announces RUNNING. false: it may not run (the report says why).
  bool enter();
  /// Steps first_step() .. the last, or until a failure, STOP or a signal.
  void run_steps();
  /// Takes the neighbours' samples sent after this agent's last step: all of them under the
  /// virtual clock, those within a grace period in real time.
  void drain();
  /// Builds the final report (links, loop, drops) and publishes it, retrying while the
  /// coordinator's reader has no room.
  void send_report();
  /// Waits for STOP (or the timeout).
  void linger();

  const AgentNode& node() const { return *node_; }
  const wire::AgentReportMsg& report() const { return report_; }
  bool ok() const { return report_.ok(); }
  long first_step() const { return first_step_; }
  /// The next step run_steps() would run (first_step() before it ran).
  long next_step() const { return next_step_; }

 private:
  class ControlSink;
  class OutputSink;

  /// One control step k; false when it ends the run.
  bool step(long k);
  /// Real-time clock: sleeps to step k's absolute deadline and notes how late it woke.
  void sleep_until_period(long k);
  /// Virtual clock: takes the neighbours' samples only when step k's inputs have not arrived,
  /// publishing the outputs held back first, and waits until they have; false on failure.
  bool wait_for_inputs(long k);
  /// Publishes the outputs held back (a batch); false (failed) when the transport had no room.
  /// `k`: the step, for the message.
  bool publish_outputs(long k);
  /// Takes control messages and answers a pending clock probe.
  void take_control();
  void publish_telemetry_batch();
  /// Builds the report's link, loop and rejection accounts.
  void fill_report();
  /// A neighbour DDS has seen gone for longer than the virtual clock's grace, named; "" else.
  std::string lost_neighbour();
  void fail(const std::string& why);
  Pacing pacing() const { return realtime_ ? Pacing::kRealtime : Pacing::kVirtual; }
  bool should_stop() const;
  std::chrono::steady_clock::time_point deadline() const { return std::chrono::steady_clock::now() + options_.timeout; }

  const Scenario& scenario_;
  const ProcessOptions& options_;
  int index_;
  int id_;
  std::string name_;  ///< "agent I", for messages
  bool realtime_;
  transport::Transport& net_;
  AgentProcessHooks hooks_;
  std::unique_ptr<ControlSink> control_;
  /// Rebuilt as a joining node if this agent enters a running group.
  std::unique_ptr<AgentNode> node_;
  std::unique_ptr<OutputSink> outputs_;
  int out_degree_;
  /// Outputs per message: 1 in real time, output_batch_steps under the virtual clock.
  int batch_steps_;
  wire::Codec codec_;
  wire::AgentReportMsg report_;
  bool ready_sent_ = false;
  long first_step_ = 0, next_step_ = 0;
  long sent_ = 0, telemetry_unsent_ = 0;
  // Real-time clock.
  bool fifo_ = false;
  std::int64_t t0_monotonic_ns_ = 0;  ///< t = 0 on CLOCK_MONOTONIC
  netem::DelayStatistics lateness_;
  long deadline_misses_ = 0;
  // Per incoming link.
  std::vector<transport::SenderStatus> senders_;  ///< DDS's latest view of each sender
  std::vector<double> lost_since_;                ///< virtual clock: when liveliness went [s]
  OutputSample out_;
  StepTelemetry telemetry_;
};

/// Runs agent `id` of `scenario` (options' file with its overrides, loaded) over Cyclone DDS to
/// the end of the scenario or until STOP / SIGINT / SIGTERM.
/// @return exit status: 0 done, 1 failed (diverged, timed out, transport error).
/// @throws ConfigError on bad input (exit status 2).
int run_agent(const Scenario& scenario, const ProcessOptions& options, int id);

}  // namespace tasksync
