#include "tasksync/distributed/agent_process.hpp"

#include <sched.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <time.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <cstdio>

#include "tasksync/distributed/clock_sync.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/runtime/simulator.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {

using transport::Channel;

namespace {

constexpr std::array<bool, transport::kChannelCount> kAgentWrites{true, true, false, true};
constexpr std::array<bool, transport::kChannelCount> kAgentReads{true, false, true, false};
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
/// Control messages are taken every this many steps while stepping (STOP needs no faster).
constexpr long kControlEverySteps = 64;

/// SCHED_FIFO, locked memory and 1 ns timer slack when permitted; warns when not.
bool enter_realtime() {
  prctl(PR_SET_TIMERSLACK, 1);
  bool granted = true;
  sched_param param{};
  param.sched_priority = kFifoPriority;
  if (sched_setscheduler(0, SCHED_FIFO, &param) != 0) {
    log::warn("SCHED_FIFO not permitted, running SCHED_OTHER");
    granted = false;
  }
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0) {
    log::warn("mlockall not permitted, pages may fault");
  }
  return granted;
}

void sleep_until(std::int64_t monotonic_deadline_ns) {
  timespec ts{static_cast<time_t>(monotonic_deadline_ns / 1'000'000'000),
              static_cast<long>(monotonic_deadline_ns % 1'000'000'000)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

wire::RunControlMsg control_message(wire::RunControlMsg::Kind kind, int id, const std::string& run_id) {
  wire::RunControlMsg m;
  m.set_kind(kind);
  m.set_agent(static_cast<std::uint32_t>(id));
  m.set_run_id(run_id);
  return m;
}

}  // namespace

/// Collects run-control messages of this run, and the coordinator's clock probes for this agent.
class AgentProcess::ControlSink final : public transport::Sink {
 public:
  ControlSink(const Scenario& scenario, const std::string& run_id, int id, bool realtime)
      : validator(scenario, run_id, realtime),
        id_(static_cast<std::uint32_t>(id)),
        task_dim_(scenario.trajectory.dim()) {}
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override {
    wire::RunControlMsg message;
    if (!validator.check(key, bytes, message)) return;
    if (message.kind() == wire::RunControlMsg::CLOCK_PROBE && message.agent() == id_) {
      probe = message;
      probe_arrival_ns = arrival_ns;  // t2
      probe_pending = true;
    } else if (message.kind() == wire::RunControlMsg::START ||
               (message.kind() == wire::RunControlMsg::RUNNING && message.agent() != id_ && !started)) {
      // START, or a running agent's word of it: so a restarted agent joins even while the
      // coordinator is down too.
      started = true;
      start_wall_ns = message.start_wall_ns();
    } else if (message.kind() == wire::RunControlMsg::STOP) {
      stopped = true;
      stop_reason = message.reason();
    } else if (message.kind() == wire::RunControlMsg::OPERATOR && message.agent() == id_ && operator_node &&
               wire::get_command(message.command(), task_dim_, command_)) {
      operator_node->file_operator(command_);  // the validator addressed it to this agent, the leader
    }
  }
  /// The leader's node, once it runs: operator commands before that are not filed.
  AgentNode* operator_node = nullptr;
  bool started = false, stopped = false;
  std::int64_t start_wall_ns = 0;
  std::string stop_reason;
  bool probe_pending = false;  ///< a clock probe awaits its reply
  wire::RunControlMsg probe;
  std::int64_t probe_arrival_ns = 0;
  wire::ControlValidator validator;

 private:
  std::uint32_t id_;
  int task_dim_;
  OperatorCommand command_;
};

/// Hands each neighbour output to the node's receive gate with the transport's arrival stamp: in
/// real time the moment it arrived, not the step that takes it (its latency is the transit).
class AgentProcess::OutputSink final : public transport::Sink {
 public:
  OutputSink(const Scenario& scenario, AgentNode& node) : validator(scenario, node) {}
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override {
    validator.admit(key, bytes, arrival_ns);
  }
  wire::OutputValidator validator;
};

AgentProcess::AgentProcess(const Scenario& scenario, const ProcessOptions& options, int index,
                           transport::Transport& net, AgentProcessHooks hooks)
    : scenario_(scenario),
      options_(options),
      index_(index),
      id_(scenario.agents[index].id),
      name_("agent " + std::to_string(id_)),
      realtime_(options.clock == Clock::kRealtime),
      net_(net),
      hooks_(std::move(hooks)),
      control_(std::make_unique<ControlSink>(scenario, options.run_id, id_, realtime_)),
      node_(std::make_unique<AgentNode>(scenario, index, pacing())),
      out_degree_(static_cast<int>(std::count_if(scenario.links.begin(), scenario.links.end(),
                                                 [&](const LinkSpec& l) { return l.from == index; }))),
      batch_steps_(realtime_ ? 1 : static_cast<int>(output_batch_steps(scenario, index))),
      senders_(node_->links().size()),
      lost_since_(node_->links().size(), -1.0) {
  report_.set_agent(static_cast<std::uint32_t>(id_));
  report_.set_ok(true);
}

AgentProcess::~AgentProcess() = default;

int AgentProcess::run() {
  if (!await_start()) return ok() && !hooks_.interrupted() ? 0 : 1;
  if (!enter()) return 1;
  run_steps();
  drain();
  send_report();
  hooks_.announce("done");
  linger();
  return ok() ? 0 : 1;
}

void AgentProcess::fail(const std::string& why) {
  report_.set_ok(false);
  report_.set_error(why);
  log::error(why);
}

bool AgentProcess::should_stop() const { return hooks_.interrupted() || control_->stopped; }

void AgentProcess::take_control() {
  net_.take(Channel::kControl, *control_);
  if (!control_->probe_pending) return;
  control_->probe_pending = false;
  net_.publish(Channel::kStatus, id_,
               wire::encode_control(clock_reply(control_->probe, control_->probe_arrival_ns, realtime_ns())));
  net_.flush();
}

bool AgentProcess::await_start() {
  // READY once every agent's output writer and reader, the coordinator's telemetry reader and its
  // control writer are matched (the coordinator probes the clocks once all are READY: a probe
  // sent before its writer matched waited for discovery past the probe's timeout); meanwhile
  // clock probes are answered.
  const auto give_up_at = deadline();
  const int in_degree = static_cast<int>(node_->links().size());
  while (!control_->started && !should_stop()) {
    take_control();
    if (!ready_sent_ && !control_->started && net_.matched_writers(Channel::kOutput) >= in_degree &&
        net_.matched_readers(Channel::kOutput) >= out_degree_ && net_.matched_readers(Channel::kTelemetry) >= 1 &&
        net_.matched_writers(Channel::kControl) >= 1) {
      net_.publish(Channel::kStatus, id_,
                   wire::encode_control(control_message(wire::RunControlMsg::READY, id_, options_.run_id)));
      net_.flush();
      ready_sent_ = true;
      hooks_.announce("ready");
    }
    if (std::chrono::steady_clock::now() > give_up_at) {
      fail(ready_sent_ ? "no START from the coordinator"
                       : "discovery incomplete: matched " + std::to_string(net_.matched_writers(Channel::kOutput)) +
                             " of " + std::to_string(in_degree) + " neighbours' outputs, " +
                             std::to_string(net_.matched_readers(Channel::kTelemetry)) + " coordinator");
      return false;
    }
    net_.wait(std::chrono::milliseconds(20));
  }
  return control_->started;
}

bool AgentProcess::enter() {
  const long steps = scenario_.steps();
  const std::int64_t period_ns = static_cast<std::int64_t>(scenario_.dt * 1e9 + 0.5);
  const std::int64_t start_wall_ns = control_->start_wall_ns;
  // START before our READY, or a start already past (under the virtual clock: by more than a
  // START takes to arrive): the group runs already, and this agent (re)joins it. In real time it
  // catches up to the group's clock; the virtual clock cannot rejoin (docs/reliability.md).
  const std::int64_t start_age_ns = realtime_ns() - start_wall_ns;
  if (!ready_sent_ || start_age_ns > (realtime_ ? period_ns : kVirtualStartAgeNs)) {
    if (!realtime_) {
      fail("the group started without this agent; under the virtual clock a restarted agent cannot rejoin "
           "(its neighbours wait for samples it never sent): restart the run, or use --clock realtime");
      return false;
    }
    const std::int64_t behind_ns = realtime_ns() + kJoinLeadNs - start_wall_ns;
    first_step_ = std::max(0L, static_cast<long>((behind_ns + period_ns - 1) / period_ns));
    if (first_step_ > steps) {
      fail("the group's run is over: joined at t = " + std::to_string(first_step_ * scenario_.dt) + " s");
      return false;
    }
    node_ = std::make_unique<AgentNode>(scenario_, index_, pacing(), /*joining=*/true);
    log::info(log::format("joining the running group at t = %.3f s", first_step_ * scenario_.dt));
  }
  next_step_ = first_step_;
  outputs_ = std::make_unique<OutputSink>(scenario_, *node_);
  if (node_->has_operator()) control_->operator_node = node_.get();
  wire::RunControlMsg running = control_message(wire::RunControlMsg::RUNNING, id_, options_.run_id);
  running.set_start_wall_ns(start_wall_ns);
  net_.publish(Channel::kStatus, id_, wire::encode_control(running));
  net_.flush();
  hooks_.announce("running");
  if (realtime_) {
    fifo_ = hooks_.enter_realtime();
    t0_monotonic_ns_ = monotonic_ns() + (start_wall_ns - realtime_ns());
  }
  return true;
}

void AgentProcess::run_steps() {
  for (; next_step_ <= scenario_.steps() && ok(); ++next_step_) {
    if (!step(next_step_)) break;
  }
  if (ok()) publish_outputs(next_step_ - 1);
  if (wire::batch_size(codec_) > 0) publish_telemetry_batch();
  net_.flush();
}

bool AgentProcess::step(long k) {
  if (realtime_) sleep_until_period(k);
  AgentNode& node = *node_;
  const bool was_in_graph = node.in_graph();
  // The leader in real time takes the operator's commands every step, before Xd(t_k) is formed.
  if (realtime_ && node.has_operator()) net_.take(Channel::kControl, *control_);
  const StepStatus status = node.begin_step(k, out_);
  if (realtime_ && node.has_operator()) node.stamp_operator_applied(realtime_ns());
  if (node.in_graph() != was_in_graph) {
    log::info(log::format("on its path at t = %.3f s: readmitting its neighbours", k * scenario_.dt));
  }
  if (status != StepStatus::kOk) {
    fail("t = " + std::to_string(k * scenario_.dt) + " s: " + describe(status));
    return false;
  }
  if (hooks_.mirror_output) hooks_.mirror_output(out_);
  // Real time: every output at once. Virtual clock: held back up to the batch, which no
  // out-neighbour can need before the sender's next step (output_batch_steps).
  wire::append_output(out_, codec_);
  if (wire::output_batch_size(codec_) >= batch_steps_ && !publish_outputs(k)) return false;
  if (realtime_) {
    net_.take(Channel::kOutput, *outputs_);
    // DDS's verdict on each neighbour. The virtual clock keeps its numbers to the link models
    // (equal to `sim`): there liveliness only ends a wait that can no longer succeed.
    for (std::size_t slot = 0; slot < senders_.size(); ++slot) {
      senders_[slot] = net_.sender_status(slot);
      node.link(static_cast<int>(slot)).set_sender_alive(senders_[slot].alive);
    }
  } else if (!wait_for_inputs(k)) {
    return false;
  }
  if (k % kControlEverySteps == 0) net_.take(Channel::kControl, *control_);
  if (should_stop()) {
    fail(hooks_.interrupted() ? "interrupted" : "stopped by the coordinator: " + control_->stop_reason);
    return false;
  }
  node.finish_step(k, k == scenario_.steps(), telemetry_);
  wire::append_step(telemetry_, codec_);
  if (wire::batch_size(codec_) == wire::kStepsPerTelemetryBatch || k == scenario_.steps()) {
    publish_telemetry_batch();
    net_.flush();
  }
  return true;
}

void AgentProcess::sleep_until_period(long k) {
  const std::int64_t deadline_ns = t0_monotonic_ns_ + k * static_cast<std::int64_t>(scenario_.dt * 1e9 + 0.5);
  sleep_until(deadline_ns);
  const double late = static_cast<double>(monotonic_ns() - deadline_ns) * 1e-9;
  lateness_.add(late);
  if (late > scenario_.dt) ++deadline_misses_;
}

bool AgentProcess::publish_outputs(long k) {
  if (wire::output_batch_size(codec_) == 0) return true;
  sent_ += wire::output_batch_size(codec_);
  // Real-time outputs are best effort and never refused; a reliable (virtual-clock) output that
  // found no room within the blocking time is lost, and a neighbour would wait for it forever.
  if (!net_.publish(Channel::kOutput, id_, wire::encode_outputs(realtime_ns(), codec_))) {
    fail("step " + std::to_string(k) + ": the output found no room in the transport: a neighbour takes no samples");
    return false;
  }
  return true;
}

bool AgentProcess::wait_for_inputs(long k) {
  AgentNode& node = *node_;
  // Samples are taken (and parsed) only once the link models say one is due.
  if (node.has_inputs_for(k)) return true;
  // Never wait while holding back own samples: a neighbour may be waiting for them (no deadlock).
  if (!publish_outputs(k)) return false;
  net_.flush();
  net_.take(Channel::kOutput, *outputs_);
  const auto give_up_at = deadline();
  while (!node.has_inputs_for(k) && !should_stop()) {
    if (std::chrono::steady_clock::now() > give_up_at) {
      fail("step " + std::to_string(k) + ": no neighbour sample for " + std::to_string(options_.timeout.count()) +
           " s");
      return false;
    }
    net_.wait(std::chrono::milliseconds(100));
    net_.take(Channel::kOutput, *outputs_);
    net_.take(Channel::kControl, *control_);
    if (const std::string lost = lost_neighbour(); !lost.empty()) {
      fail("step " + std::to_string(k) + ": " + lost + "; the virtual clock cannot go on without it");
      return false;
    }
  }
  return true;
}

std::string AgentProcess::lost_neighbour() {
  const double now = static_cast<double>(monotonic_ns()) * 1e-9;
  for (std::size_t slot = 0; slot < lost_since_.size(); ++slot) {
    const transport::SenderStatus status = net_.sender_status(slot);
    if (status.alive || status.counters.liveliness_lost == 0) {
      lost_since_[slot] = -1.0;
    } else if (lost_since_[slot] < 0.0) {
      lost_since_[slot] = now;
    } else if (now - lost_since_[slot] > kVirtualLostGrace) {
      return "neighbour " + std::to_string(node_->links()[slot].sender()) + " is gone (DDS liveliness lost " +
             std::to_string(status.counters.liveliness_lost) + " time(s))";
    }
  }
  return "";
}

void AgentProcess::publish_telemetry_batch() {
  if (!net_.publish(Channel::kTelemetry, id_, wire::encode_batch(codec_))) ++telemetry_unsent_;
}

void AgentProcess::drain() {
  const auto give_up_at =
      realtime_ ? std::chrono::steady_clock::now() + kRealtimeDrainGrace : deadline();
  while (ok() && !node_->has_received_through(scenario_.steps()) && !should_stop() &&
         std::chrono::steady_clock::now() < give_up_at) {
    net_.wait(std::chrono::milliseconds(20));
    net_.take(Channel::kOutput, *outputs_);
    net_.take(Channel::kControl, *control_);
  }
}

void AgentProcess::fill_report() {
  report_.set_sent(sent_);
  wire::put_counts(outputs_->validator.rejected_unattributed(), *report_.mutable_outputs_rejected_unattributed());
  wire::put_counts(control_->validator.rejected(), *report_.mutable_control_rejected());
  report_.clear_links();
  for (std::size_t slot = 0; slot < node_->links().size(); ++slot) {
    senders_[slot] = net_.sender_status(slot);  // the virtual clock reads it only here
    const IncomingLink& link = node_->links()[slot];
    wire::LinkStatsMsg* stats = report_.add_links();
    stats->set_from(static_cast<std::uint32_t>(link.sender()));
    stats->set_to(static_cast<std::uint32_t>(id_));
    wire::put_link({link.result(), senders_[slot].counters}, *stats);
  }
  if (realtime_) {
    wire::LoopStatsMsg* loop = report_.mutable_loop();
    loop->set_steps(lateness_.count());
    loop->set_deadline_misses(deadline_misses_);
    loop->set_lateness_p50(lateness_.quantile(0.5));
    loop->set_lateness_p99(lateness_.quantile(0.99));
    loop->set_lateness_max(lateness_.max());
    loop->set_realtime_scheduling(fifo_);
  }
  report_.set_telemetry_unsent(telemetry_unsent_);
  if (telemetry_unsent_ > 0) {
    log::warn(std::to_string(telemetry_unsent_) + " telemetry batches dropped: the coordinator did not take them in time");
  }
}

void AgentProcess::send_report() {
  fill_report();
  const auto give_up_at = deadline();
  while (!net_.publish(Channel::kTelemetry, id_, wire::encode_report(report_, codec_)) && !hooks_.interrupted() &&
         std::chrono::steady_clock::now() < give_up_at) {
    net_.wait(std::chrono::milliseconds(50));
  }
  net_.flush();
}

void AgentProcess::linger() {
  const auto give_up_at = deadline();
  while (!should_stop() && std::chrono::steady_clock::now() < give_up_at) {
    net_.wait(std::chrono::milliseconds(50));
    net_.take(Channel::kControl, *control_);
  }
}

int run_agent(const Scenario& scenario, const ProcessOptions& options, int id) {
  const int index = wire::agent_index(scenario, static_cast<std::uint32_t>(id));
  if (index < 0) throw ConfigError(options.scenario_file + ": agents: no agent has id " + std::to_string(id));

  boost::asio::io_context io;
  bool interrupted = false;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) { interrupted = !ec; });

  transport::DdsOptions dds = dds_options(options, kAgentWrites, kAgentReads);
  dds.output_sender = static_cast<std::uint32_t>(id);
  dds.participant_lease = participant_lease(scenario.agents.size());
  // Failure detection (docs/reliability.md), in real time only: the liveliness lease and the
  // deadline. Cyclone asserts an AUTOMATIC lease through the participant's message writer, to
  // every participant of the domain, matched or not: at a 0.25 s lease that is O(N^2) packets,
  // about 15 000 a second at N = 64 (docs/transport.md), which starves discovery on a small host. The virtual clock
  // needs liveliness only to end a wait that can no longer succeed: there a dead neighbour is
  // seen when DDS forgets its participant (participant_lease).
  if (options.clock == Clock::kRealtime) {
    dds.output_liveliness_lease = scenario.failure.liveliness_lease;
    dds.output_deadline = scenario.failure.deadline;
  }
  const CommunicationGraph graph = scenario.graph();
  for (const int link : graph.incoming(index)) {
    dds.output_subscriptions.push_back(static_cast<std::uint32_t>(scenario.agents[scenario.links[link].from].id));
  }
  dds.user_data = encode_announcement(announcement("agent", id, options.run_id, "starting"));
  dds.ros2_mirror = scenario.ros2_mirror;
  transport::DdsTransport net(with_security(dds, scenario, agent_identity(id)));
  AgentProcessHooks hooks{[&] {
                            io.poll();
                            return interrupted;
                          },
                          enter_realtime,
                          [&](const char* state) {
                            net.set_user_data(encode_announcement(announcement("agent", id, options.run_id, state)));
                          },
                          {}};
  if (scenario.ros2_mirror) {
    hooks.mirror_output = [&net](const OutputSample& o) {
      net.publish_ros2_output(realtime_ns(), o.step, {o.r.data(), static_cast<std::size_t>(o.r.size())},
                              {o.x.data(), static_cast<std::size_t>(o.x.size())});
    };
  }
  AgentProcess process(scenario, options, index, net, std::move(hooks));
  return process.run();
}

}  // namespace tasksync
