#include "tasksync/distributed/agent_process.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <cstdio>
#include <memory>

#include "tasksync/distributed/clock_sync.hpp"
#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/netem/delay_statistics.hpp"
#include "tasksync/runtime/config_node.hpp"
#include "tasksync/runtime/simulator.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

constexpr std::array<bool, transport::kChannelCount> kAgentWrites{true, true, true};
constexpr std::array<bool, transport::kChannelCount> kAgentReads{true, false, true};
constexpr std::int32_t kFifoPriority = 50;
/// A joining agent's first step is this far ahead of the group's clock: time to set up [ns].
constexpr std::int64_t kJoinLeadNs = 20'000'000;
/// Under the virtual clock a START older than this on arrival was given before this agent
/// started: it was restarted into a running group [ns].
constexpr std::int64_t kVirtualStartAgeNs = 2'000'000'000;
/// The virtual clock gives up on a neighbour DDS has seen gone this long [s] (longer than any
/// pause of a loaded machine's lease renewal).
constexpr double kVirtualLostGrace = 2.0;
/// How long a real-time agent waits for its neighbours' last samples after its own last step.
constexpr auto kRealtimeDrainGrace = std::chrono::milliseconds(200);

/// Hands each neighbour output to the node's receive gate, stamped with when it was taken.
class OutputSink final : public transport::Sink {
 public:
  OutputSink(const Scenario& scenario, AgentNode& node) : validator(scenario, node) {}
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes) override {
    validator.admit(key, bytes, realtime_ns());
  }
  wire::OutputValidator validator;
};

/// Collects run-control messages of this run, and the coordinator's clock probes for this agent.
class ControlSink final : public transport::Sink {
 public:
  ControlSink(const Scenario& scenario, const std::string& run_id, int id, bool realtime)
      : validator(scenario, run_id, realtime, "agent " + std::to_string(id)), id_(static_cast<std::uint32_t>(id)) {}
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes) override {
    const std::int64_t taken_ns = realtime_ns();  // t2 of a clock probe
    wire::RunControl message;
    if (!validator.check(key, bytes, message)) return;
    if (message.kind() == wire::RunControl::CLOCK_PROBE && message.agent() == id_) {
      probe = message;
      probe_taken_ns = taken_ns;
      probe_pending = true;
    } else if (message.kind() == wire::RunControl::START ||
               (message.kind() == wire::RunControl::RUNNING && message.agent() != id_ && !started)) {
      // START, or a running agent's word of it: so a restarted agent joins even while the
      // coordinator is down too.
      started = true;
      start_wall_ns = message.start_wall_ns();
    } else if (message.kind() == wire::RunControl::STOP) {
      stopped = true;
      stop_reason = message.reason();
    }
  }
  bool started = false, stopped = false;
  std::int64_t start_wall_ns = 0;
  std::string stop_reason;
  bool probe_pending = false;  ///< a clock probe awaits its reply
  wire::RunControl probe;
  std::int64_t probe_taken_ns = 0;
  wire::ControlValidator validator;

 private:
  std::uint32_t id_;
};

/// A neighbour that DDS has seen gone for kVirtualLostGrace: what the virtual clock then says
/// before giving up ("" while every neighbour is alive, or gone for less).
std::string lost_neighbour(transport::Transport& net, const AgentNode& node, std::vector<double>& lost_since) {
  const double now = static_cast<double>(monotonic_ns()) * 1e-9;
  for (std::size_t slot = 0; slot < lost_since.size(); ++slot) {
    const transport::SenderStatus status = net.sender_status(slot);
    if (status.alive || status.liveliness_lost == 0) {
      lost_since[slot] = -1.0;
    } else if (lost_since[slot] < 0.0) {
      lost_since[slot] = now;
    } else if (now - lost_since[slot] > kVirtualLostGrace) {
      return "neighbour " + std::to_string(node.links()[slot].sender()) + " is gone (DDS liveliness lost " +
             std::to_string(status.liveliness_lost) + " time(s))";
    }
  }
  return "";
}

/// SCHED_FIFO, locked memory and 1 ns timer slack when permitted; warns when not.
bool enter_realtime(int id) {
  prctl(PR_SET_TIMERSLACK, 1);
  bool granted = true;
  sched_param param{};
  param.sched_priority = kFifoPriority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    std::fprintf(stderr, "agent %d: warning: SCHED_FIFO not permitted, running SCHED_OTHER\n", id);
    granted = false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    std::fprintf(stderr, "agent %d: warning: mlockall not permitted, pages may fault\n", id);
  }
  return granted;
}

void sleep_until(std::int64_t monotonic_deadline_ns) {
  timespec ts{static_cast<time_t>(monotonic_deadline_ns / 1'000'000'000),
              static_cast<long>(monotonic_deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace

int run_agent(const ProcessOptions& options, int id) {
  const Scenario scenario = load_scenario(options.scenario_file, options.overrides);
  const int index = wire::agent_index(scenario, id);
  if (index < 0) throw ConfigError(options.scenario_file + ": agents: no agent has id " + std::to_string(id));
  const std::string name = "agent " + std::to_string(id);

  boost::asio::io_context io;
  bool interrupted = false;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) { interrupted = !ec; });

  // The node is rebuilt as a joining one if this agent turns out to start into a running group.
  auto node_ptr = std::make_unique<AgentNode>(scenario, index);
  transport::DdsOptions dds = dds_options(options, kAgentWrites, kAgentReads);
  dds.output_sender = id;
  // Failure detection (docs/reliability.md): liveliness under both clocks, the deadline only in
  // real time, where samples come at the period.
  dds.output_liveliness_lease = scenario.failure.liveliness_lease;
  if (options.clock == Clock::kRealtime) dds.output_deadline = scenario.failure.deadline;
  for (const IncomingLink& link : node_ptr->links()) dds.output_subscriptions.push_back(link.sender());
  int out_degree = 0;
  for (const LinkSpec& link : scenario.links) out_degree += link.from == index ? 1 : 0;
  transport::DdsTransport net(with_security(dds, scenario, agent_identity(id)));
  ControlSink control(scenario, options.run_id, id, options.clock == Clock::kRealtime);
  wire::Codec codec;
  wire::AgentReport report;
  report.set_agent(id);
  report.set_ok(true);

  auto fail = [&](const std::string& why) {
    report.set_ok(false);
    report.set_error(why);
    std::fprintf(stderr, "%s: %s\n", name.c_str(), why.c_str());
  };
  const auto deadline_of = [&] { return std::chrono::steady_clock::now() + options.timeout; };

  // Discovery: every agent's output writer and reader matched, and the coordinator's telemetry
  // reader; then READY, answering clock probes, then wait for START.
  auto give_up_at = deadline_of();
  bool ready_sent = false;
  while (!control.started && !interrupted && !control.stopped) {
    io.poll();
    net.take(Channel::kControl, control);
    if (control.probe_pending) {
      control.probe_pending = false;
      net.publish(Channel::kControl, id,
                  wire::encode_control(clock_reply(control.probe, control.probe_taken_ns, realtime_ns())));
      net.flush();
    }
    const int in_degree = static_cast<int>(node_ptr->links().size());
    if (!ready_sent && !control.started && net.matched_writers(Channel::kOutput) >= in_degree &&
        net.matched_readers(Channel::kOutput) >= out_degree && net.matched_readers(Channel::kTelemetry) >= 1) {
      wire::RunControl ready;
      ready.set_kind(wire::RunControl::READY);
      ready.set_agent(id);
      ready.set_run_id(options.run_id);
      const auto bytes = wire::encode_control(ready);
      net.publish(Channel::kControl, id, bytes);
      net.flush();
      ready_sent = true;
    }
    if (std::chrono::steady_clock::now() > give_up_at) {
      fail(ready_sent ? "no START from the coordinator"
                      : "discovery incomplete: matched " + std::to_string(net.matched_writers(Channel::kOutput)) +
                            " of " + std::to_string(node_ptr->links().size()) + " neighbours' outputs, " +
                            std::to_string(net.matched_readers(Channel::kTelemetry)) + " coordinator");
      return 1;
    }
    net.wait(std::chrono::milliseconds(20));
  }
  if (!control.started) return interrupted ? 1 : 0;

  const bool realtime = options.clock == Clock::kRealtime;
  const long steps = scenario.steps();
  const std::int64_t period_ns = static_cast<std::int64_t>(scenario.dt * 1e9 + 0.5);
  // START before our READY, or a start already past (under the virtual clock: by more than a
  // START takes to arrive): the group runs already, and this agent (re)joins it. In real time it
  // catches up to the group's clock; the virtual clock cannot rejoin (docs/reliability.md).
  long first_step = 0;
  const std::int64_t start_age_ns = realtime_ns() - control.start_wall_ns;
  if (!ready_sent || start_age_ns > (realtime ? period_ns : kVirtualStartAgeNs)) {
    if (!realtime) {
      fail("the group started without this agent; under the virtual clock a restarted agent cannot rejoin "
           "(its neighbours wait for samples it never sent): restart the run, or use --clock realtime");
      return 1;
    }
    const std::int64_t behind_ns = realtime_ns() + kJoinLeadNs - control.start_wall_ns;
    first_step = std::max(0L, static_cast<long>((behind_ns + period_ns - 1) / period_ns));
    if (first_step > steps) {
      fail("the group's run is over: joined at t = " + std::to_string(first_step * scenario.dt) + " s");
      return 1;
    }
    node_ptr = std::make_unique<AgentNode>(scenario, index, /*joining=*/true);
    std::fprintf(stderr, "%s: joining the running group at t = %.3f s\n", name.c_str(), first_step * scenario.dt);
  }
  AgentNode& node = *node_ptr;
  OutputSink outputs(scenario, node);
  {
    wire::RunControl running;
    running.set_kind(wire::RunControl::RUNNING);
    running.set_agent(id);
    running.set_run_id(options.run_id);
    running.set_start_wall_ns(control.start_wall_ns);
    net.publish(Channel::kControl, id, wire::encode_control(running));
    net.flush();
  }
  netem::DelayStatistics lateness;
  long deadline_misses = 0;
  bool fifo = false;
  std::int64_t t0_monotonic = 0;
  if (realtime) {
    fifo = enter_realtime(id);
    t0_monotonic = monotonic_ns() + (control.start_wall_ns - realtime_ns());
  }

  OutputSample out;
  StepTelemetry telemetry;
  long sent = 0;
  long telemetry_unsent = 0;
  const std::size_t in_degree = node.links().size();
  std::vector<transport::SenderStatus> senders(in_degree);
  std::vector<double> lost_since(in_degree, -1.0);  ///< virtual clock: when liveliness went [s]
  for (long k = first_step; k <= steps && report.ok(); ++k) {
    if (realtime) {
      const std::int64_t deadline = t0_monotonic + k * period_ns;
      sleep_until(deadline);
      const double late = static_cast<double>(monotonic_ns() - deadline) * 1e-9;
      lateness.add(late);
      if (late > scenario.dt) ++deadline_misses;
    }
    const bool was_in_graph = node.in_graph();
    const StepStatus status = node.begin_step(k, out);
    if (node.in_graph() != was_in_graph) {
      std::fprintf(stderr, "%s: on its path at t = %.3f s: readmitting its neighbours\n", name.c_str(), k * scenario.dt);
    }
    if (status != StepStatus::kOk) {
      fail("t = " + std::to_string(k * scenario.dt) + " s: " + describe(status));
      break;
    }
    net.publish(Channel::kOutput, id, wire::encode_output(out, realtime_ns(), codec));
    ++sent;
    net.take(Channel::kOutput, outputs);
    // DDS's verdict on each neighbour. The virtual clock keeps its numbers to the link models
    // (equal to `sim`): there liveliness only ends a wait that can no longer succeed.
    for (std::size_t slot = 0; slot < in_degree; ++slot) {
      senders[slot] = net.sender_status(slot);
      if (realtime) node.link(static_cast<int>(slot)).set_sender_alive(senders[slot].alive);
    }
    if (!realtime) {
      // Virtual clock: wait on the transport for the samples the link model says have arrived.
      give_up_at = deadline_of();
      if (!node.has_inputs_for(k)) net.flush();  // never wait while holding back own samples
      while (!node.has_inputs_for(k) && !interrupted && !control.stopped) {
        if (std::chrono::steady_clock::now() > give_up_at) {
          fail("step " + std::to_string(k) + ": no neighbour sample for " +
               std::to_string(options.timeout.count()) + " s");
          break;
        }
        net.wait(std::chrono::milliseconds(100));
        net.take(Channel::kOutput, outputs);
        io.poll();
        net.take(Channel::kControl, control);
        if (const std::string lost = lost_neighbour(net, node, lost_since); !lost.empty()) {
          fail("step " + std::to_string(k) + ": " + lost + "; the virtual clock cannot go on without it");
          break;
        }
      }
    }
    io.poll();
    if (k % 64 == 0) net.take(Channel::kControl, control);
    if (interrupted || control.stopped) {
      fail(interrupted ? "interrupted" : "stopped by the coordinator: " + control.stop_reason);
      break;
    }
    if (!report.ok()) break;
    node.finish_step(k, k == steps, telemetry);
    wire::append_step(telemetry, codec);
    if (wire::batch_size(codec) == wire::kStepsPerTelemetryBatch || k == steps) {
      if (!net.publish(Channel::kTelemetry, id, wire::encode_batch(codec))) ++telemetry_unsent;
      net.flush();
    }
  }
  if (wire::batch_size(codec) > 0 && !net.publish(Channel::kTelemetry, id, wire::encode_batch(codec))) {
    ++telemetry_unsent;
  }
  net.flush();

  // Take what the neighbours still send after our last step, so the link counts are complete:
  // everything, under the virtual clock (reliable); what arrives within a grace period, else.
  give_up_at = realtime ? std::chrono::steady_clock::now() + kRealtimeDrainGrace : deadline_of();
  while (report.ok() && !node.has_received_through(steps) && !interrupted && !control.stopped &&
         std::chrono::steady_clock::now() < give_up_at) {
    net.wait(std::chrono::milliseconds(20));
    net.take(Channel::kOutput, outputs);
    net.take(Channel::kControl, control);
    io.poll();
  }
  report.set_sent(sent);
  wire::put_counts(outputs.validator.rejected_unattributed(), *report.mutable_outputs_rejected_unattributed());
  wire::put_counts(control.validator.rejected(), *report.mutable_control_rejected());
  for (std::size_t slot = 0; slot < node.links().size(); ++slot) {
    LinkResult result = node.links()[slot].result();
    result.dds = LinkResult::Dds{senders[slot].deadline_missed, senders[slot].liveliness_lost};
    wire::LinkStats* link = report.add_links();
    link->set_from(node.links()[slot].sender());
    link->set_to(id);
    wire::put_link(result, *link);
  }
  if (realtime) {
    wire::LoopStats* loop = report.mutable_loop();
    loop->set_steps(lateness.count());
    loop->set_deadline_misses(deadline_misses);
    loop->set_lateness_p50(lateness.quantile(0.5));
    loop->set_lateness_p99(lateness.quantile(0.99));
    loop->set_lateness_max(lateness.max());
    loop->set_realtime_scheduling(fifo);
  }
  report.set_telemetry_unsent(telemetry_unsent);
  if (telemetry_unsent > 0) {
    std::fprintf(stderr, "%s: %ld telemetry batches dropped: the coordinator did not take them in time\n", name.c_str(),
                 telemetry_unsent);
  }
  // The report must arrive: retry while the coordinator's reader has no room.
  give_up_at = deadline_of();
  while (!net.publish(Channel::kTelemetry, id, wire::encode_report(report, codec)) && !interrupted &&
         std::chrono::steady_clock::now() < give_up_at) {
    net.wait(std::chrono::milliseconds(50));
    io.poll();
  }
  net.flush();

  // Linger until the coordinator says STOP, so reliable data is delivered before we leave.
  give_up_at = deadline_of();
  while (!control.stopped && !interrupted && std::chrono::steady_clock::now() < give_up_at) {
    net.wait(std::chrono::milliseconds(50));
    net.take(Channel::kControl, control);
    io.poll();
  }
  return report.ok() ? 0 : 1;
}

}  // namespace tasksync
