#include "tasksync/distributed/coordinator.hpp"

#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <algorithm>
#include <cstdio>
#include <memory>

#include "tasksync/distributed/live_stream.hpp"
#include "tasksync/distributed/live_view.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/distributed/status_server.hpp"
#include "tasksync/log/log.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

constexpr std::array<bool, transport::kChannelCount> kCoordinatorWrites{false, false, true, false};
constexpr std::array<bool, transport::kChannelCount> kCoordinatorReads{false, true, false, true};
/// Lead of the real-time start over the START message, for it to reach every agent [ns].
constexpr std::int64_t kRealtimeStartLeadNs = 500'000'000;
/// The shortest pass of the collect loop, its rest spent serving the process's events. Every
/// telemetry batch that arrives wakes the loop: at N = 128 that was thousands of passes a second,
/// most of a core in epoll and wake-ups, taken from the agents and from a live page on the same
/// host (docs/live-view.md). The live view's frames (50/s at most) and the operator's commands,
/// served at once within the rest, lose nothing by it.
constexpr std::chrono::milliseconds kCollectPass{5};

}  // namespace

ReadySink::ReadySink(const Scenario& scenario, const std::string& run_id, bool realtime)
    : validator(scenario, run_id, realtime), s_(scenario), ready_at_(scenario.agents.size()) {}

void ReadySink::on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t) {
  wire::RunControlMsg m;
  if (!validator.check(key, bytes, m)) return;
  if (m.kind() == wire::RunControlMsg::READY) {
    auto& at = ready_at_[wire::agent_index(s_, m.agent())];  // a known agent
    if (!at) at = std::chrono::steady_clock::now();
  }
  if (m.kind() == wire::RunControlMsg::RUNNING) {
    running = true;
    running_start_wall_ns = m.start_wall_ns();
  }
}

std::string ReadySink::missing() const {
  std::string out;
  for (std::size_t i = 0; i < ready_at_.size(); ++i) {
    if (!ready_at_[i]) out += (out.empty() ? "" : ", ") + std::to_string(s_.agents[i].id);
  }
  return out;
}

Coordinator::Coordinator(const Scenario& scenario, const ProcessOptions& options, transport::Transport& net,
                         RunRecorder& recorder, Poll poll, bool progress, Announce announce)
    : s_(scenario), options_(options), net_(net), recorder_(recorder), poll_(std::move(poll)),
      announce_(std::move(announce)), progress_(progress),
      realtime_(options.clock == Clock::kRealtime), ready_(scenario, options.run_id, realtime_),
      telemetry_(scenario, realtime_,
                 [this](std::span<const StepTelemetry> step) {
                   recorder_.record(step);
                   if (step_observer_) step_observer_(step);
                 }),
      clocks_(scenario.agents.size()),
      console_(scenario) {}

double Coordinator::scenario_time() const {
  if (realtime_) return std::max(0.0, 1e-9 * static_cast<double>(realtime_ns() - start_wall_ns_));
  return std::max(0L, telemetry_.aligner().next_step() - 1) * s_.dt;
}

void Coordinator::on_operator_frame(std::string_view frame) {
  const OperatorSpec& op = s_.operator_spec;
  if (!op.enabled() || !op.trace.empty() || !collecting_) return;
  if (console_.submit(frame)) publish_operator_command();
}

void Coordinator::publish_operator_command() {
  const std::optional<OperatorCommand> command = console_.next(scenario_time(), realtime_ns());
  if (!command) return;
  const OperatorSpec& op = s_.operator_spec;
  wire::RunControlMsg m;
  m.set_kind(wire::RunControlMsg::OPERATOR);
  m.set_run_id(options_.run_id);
  m.set_agent(static_cast<std::uint32_t>(s_.agents[op.agent].id));
  wire::put_command(*command, *m.mutable_command());
  net_.publish(Channel::kControl, wire::control_key(m), wire::encode_control(m));
  net_.flush();
}

void Coordinator::feed_operator_script() {
  const std::vector<ScriptedFrame>& script = s_.operator_spec.script;
  const double now = scenario_time();
  for (; script_next_ < script.size() && script[script_next_].t <= now; ++script_next_) {
    on_operator_frame(script[script_next_].frame);
  }
}

int Coordinator::run(SteadyClock::time_point wall_start) {
  wall_start_ = wall_start;
  wait_for_agents();
  start();
  if (start_wall_ns_ != 0) announce_("running");  // START sent, or resumed
  try {
    collect();
  } catch (const std::exception& e) {  // whatever stopped it, the agents hear STOP and summary.json says so
    collecting_ = false;
    failure_ = std::string("the coordinator stopped collecting: ") + e.what();
  }
  stop();
  const int status = summarize(wall_start);
  announce_("done");
  return status;
}

void Coordinator::publish_control(wire::RunControlMsg::Kind kind, std::int64_t start_wall_ns,
                                  const std::string& reason) {
  wire::RunControlMsg m;
  m.set_kind(kind);
  m.set_run_id(options_.run_id);
  m.set_start_wall_ns(start_wall_ns);
  m.set_reason(reason);
  net_.publish(Channel::kControl, wire::control_key(m), wire::encode_control(m));
  net_.flush();
}

void Coordinator::wait_for_agents() {
  const auto give_up_at = SteadyClock::now() + options_.timeout;
  while (!ready_.missing().empty() && !ready_.running && !interrupted_) {
    net_.wait(std::chrono::milliseconds(50));
    net_.take(Channel::kStatus, ready_);
    poll();
    if (SteadyClock::now() > give_up_at) {
      failure_ = "agents not ready after " + std::to_string(options_.timeout.count()) + " s: " + ready_.missing();
      return;
    }
  }
  if (ready_.missing().empty()) report_discovery();
}

void Coordinator::report_discovery() const {
  std::vector<double> ready_s;
  for (const auto& at : ready_.ready_at()) ready_s.push_back(seconds_since_start(*at));
  std::sort(ready_s.begin(), ready_s.end());
  log::info(log::format("%zu agents READY %.3f s (first) / %.3f s (median) / %.3f s (last) after this process started",
                        ready_s.size(), ready_s.front(), ready_s[ready_s.size() / 2], ready_s.back()));
}

double Coordinator::seconds_since_start(SteadyClock::time_point t) const {
  return std::chrono::duration<double>(t - wall_start_).count();
}

void Coordinator::start() {
  if (ready_.running) {
    // Restarted mid-run: no clock exchange, no START; collect from the next complete step on.
    resumed_ = true;
    start_wall_ns_ = ready_.running_start_wall_ns;
    telemetry_.aligner().resume();
    run_state_ = "running";
    log::info(log::format("the group is running already (START at wall time %.6f s): resuming",
                          static_cast<double>(start_wall_ns_) * 1e-9));
    return;
  }
  if (!failure_.empty() || interrupted_) return;
  std::vector<std::uint32_t> ids;
  for (const AgentSpec& a : s_.agents) ids.push_back(static_cast<std::uint32_t>(a.id));
  try {
    const auto probes_began = SteadyClock::now();
    clocks_ = probe_clocks(net_, options_.run_id, ready_.validator, ids);
    probed_ = true;
    log::info(log::format("clock probes took %.3f s, START %.3f s after this process started",
                          std::chrono::duration<double>(SteadyClock::now() - probes_began).count(),
                          seconds_since_start(SteadyClock::now())));
    std::string offsets;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      char text[96];
      std::snprintf(text, sizeof text, "%sagent %u %+.3f ms (rtt %.3f ms)", i ? ", " : "", ids[i],
                    clocks_[i].offset * 1e3, clocks_[i].round_trip * 1e3);
      offsets += text;
    }
    log::info("clock offsets against this host: " + offsets);
    const std::int64_t start_wall_ns = realtime_ns() + (realtime_ ? kRealtimeStartLeadNs : 0);
    // The virtual clock does not read the start time; an agent that finds it long past knows it
    // was restarted into a running group.
    publish_control(wire::RunControlMsg::START, start_wall_ns, "");
    start_wall_ns_ = start_wall_ns;
    run_state_ = "running";
  } catch (const std::runtime_error& e) {  // the transport could not send a probe or START
    failure_ = std::string("the run was not started: ") + e.what();
    return;
  }
  // Scripts that act at a scenario time (deploy/netns/lan.sh's link cuts) read this line.
  log::info(log::format("START%s at wall time %.6f s", realtime_ ? ": t = 0" : " (virtual clock)",
                        static_cast<double>(start_wall_ns_) * 1e-9));
}

void Coordinator::collect() {
  StepAligner& steps = telemetry_.aligner();
  auto last_progress = SteadyClock::now();
  auto give_up_at = SteadyClock::now() + options_.timeout;
  long last_next = 0;
  std::vector<int> lost;  ///< agents that never sent their final report
  collecting_ = true;
  while (failure_.empty() && !interrupted_) {
    if (steps.next_step() > s_.steps()) {
      if (steps.all_finished()) break;
      // An agent that died and did not come back sends no report: wait a while, then say so.
      if (realtime_ && !(lost = steps.silent_unfinished(SteadyClock::now(), kAgentLostAfter)).empty()) break;
    }
    net_.wait(std::chrono::milliseconds(50));
    const auto pass = SteadyClock::now();
    net_.take(Channel::kTelemetry, telemetry_);
    poll(std::max(std::chrono::milliseconds(0),
                  std::chrono::ceil<std::chrono::milliseconds>(pass + kCollectPass - SteadyClock::now())));
    feed_operator_script();
    publish_operator_command();  // the newest of a burst, once the rate allows
    if (!telemetry_.failure().empty()) failure_ = telemetry_.failure();
    if (realtime_) steps.record_without_silent(SteadyClock::now(), kAgentLostAfter);
    const auto now = SteadyClock::now();
    if (steps.next_step() != last_next) {
      last_next = steps.next_step();
      give_up_at = now + options_.timeout;
    } else if (now > give_up_at) {
      failure_ = "no progress for " + std::to_string(options_.timeout.count()) + " s at step " +
                 std::to_string(steps.next_step());
    }
    if (progress_ && now - last_progress > std::chrono::milliseconds(200)) {
      last_progress = now;
      std::fprintf(stderr, "\r  t = %6.2f / %.2f s   worst sync error %.4f m   dropped %ld ",
                   recorder_.metrics().last_time(), s_.duration, recorder_.metrics().worst_sync_error(),
                   steps.dropped());
    }
  }
  collecting_ = false;
  if (progress_) std::fprintf(stderr, "\r%70s\r", "");
  if (failure_.empty()) failure_ = describe_lost(lost);
}

std::string Coordinator::describe_lost(const std::vector<int>& lost) const {
  std::string out;
  for (const int a : lost) {
    const auto& gaps = telemetry_.aligner().gaps()[a];
    out += (out.empty() ? "" : "; ") + std::string("agent ") + std::to_string(s_.agents[a].id) +
           " sent no final report" +
           (gaps.empty() ? "" : " (its telemetry stopped at t = " + std::to_string(gaps.back().first) + " s)");
  }
  return out;
}

void Coordinator::stop() {
  status_ = interrupted_ ? "incomplete" : failure_.empty() ? "ok" : "failed";
  try {
    publish_control(wire::RunControlMsg::STOP, 0, status_);
  } catch (const std::runtime_error& e) {  // the agents stop on their own after --timeout
    failure_ += (failure_.empty() ? "" : "; ") + std::string("STOP was not sent: ") + e.what();
    status_ = "failed";
  }
  run_state_ = status_;
}

int Coordinator::summarize(SteadyClock::time_point wall_start) {
  const auto links = reported_links(s_, telemetry_.reports());
  RunEnd end;
  end.senders.resize(links.size());
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (!links[l]) continue;
    recorder_.set_link_result(static_cast<int>(l), links[l]->result);
    end.senders[l] = links[l]->sender;
  }
  end.clock = options_.clock;
  end.run_id = options_.run_id;
  end.status = status_;
  // A failed STOP outranks the interruption: it is what the operator must act on.
  end.error = status_ == "incomplete" ? "interrupted by a signal" : failure_;
  end.start_wall_ns = start_wall_ns_;
  end.probed = probed_;
  if (resumed_) end.resumed_at = telemetry_.aligner().resumed_at();
  end.telemetry_invalid = telemetry_.invalid();
  end.telemetry_dropped = telemetry_.aligner().dropped();
  end.control_rejected = ready_.validator.rejected();
  end.clocks = clocks_;
  end.gaps = telemetry_.aligner().gaps();
  const RunSummary summary =
      summarize_run(s_, end, telemetry_.reports(), telemetry_.live_graph(), recorder_.metrics().link_results());
  for (const std::string& w : summary.warnings) log::warn(w);
  nlohmann::json run_keys = summary.run_keys;
  // The console's frames: only a live operator has any (a replay takes none).
  if (s_.operator_spec.enabled() && s_.operator_spec.trace.empty()) run_keys["operator"] = console_.summary();
  recorder_.finish(run_keys, std::chrono::duration<double>(SteadyClock::now() - wall_start).count(),
                   summary.additions);
  if (!failure_.empty()) log::error("run failed: " + failure_);
  return end.status == "ok" ? 0 : 1;
}

int run_coordinator(const Scenario& scenario, const ProcessOptions& options, const std::filesystem::path& out_dir) {
  const auto wall_start = Coordinator::SteadyClock::now();
  boost::asio::io_context io;
  bool interrupted = false;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) { interrupted = !ec; });
  transport::DdsOptions dds = dds_options(options, kCoordinatorWrites, kCoordinatorReads);
  dds.participant_lease = participant_lease(scenario.agents.size());
  dds.user_data = encode_announcement(announcement("coordinator", 0, options.run_id, "waiting"));
  transport::DdsTransport net(with_security(dds, scenario, kCoordinatorIdentity));
  if (!options.run_id_checked) refuse_live_run_id(net, options);
  // The port before any file: one that cannot be had is refused (exit 2) with nothing written.
  std::unique_ptr<StatusServer> status_server;
  if (options.status_port >= 0) {
    status_server = std::make_unique<StatusServer>(io, static_cast<unsigned short>(options.status_port));
  }
  RunRecorder recorder(scenario, out_dir);
  Coordinator coordinator(
      scenario, options, net, recorder,
      [&](std::chrono::milliseconds within) {
        if (within.count() > 0) {
          io.run_for(within);
        } else {
          io.poll();
        }
        io.restart();  // run_for and poll stop the context when they run out of work
        return interrupted;
      },
      isatty(STDERR_FILENO) != 0,
      [&](const char* state) {
        net.set_user_data(encode_announcement(announcement("coordinator", 0, options.run_id, state)));
      });
  LiveStream live(scenario);
  std::string frame;
  if (status_server) {
    status_server->set_handler([&](const std::string& target) {
      return live_view(target, scenario, options.run_id, recorder.metrics(), coordinator.telemetry());
    });
    status_server->set_live_hello(live.hello());
    // The page's operator frames (drag, gamepad) go to the leader like any command (docs/operator.md).
    status_server->set_client_message_handler([&](std::string_view f) { coordinator.on_operator_frame(f); });
    // Frames are encoded only while someone watches, at most one per LiveStream::kFramePeriod.
    coordinator.set_step_observer([&](std::span<const StepTelemetry> step) {
      if (status_server->live_clients() > 0 &&
          live.encode_due(step, coordinator.run_state(), LiveStream::SteadyClock::now(), frame)) {
        status_server->broadcast(frame);
      }
    });
    log::info(log::format("live view at http://127.0.0.1:%u/ (also /status, /metrics, WebSocket /live)",
                          status_server->port()));
  }
  const int status = coordinator.run(wall_start);
  if (status_server) {
    // The run's end to the pages open, given a moment to leave.
    status_server->broadcast(LiveStream::run_frame(coordinator.run_state()));
    io.run_for(std::chrono::milliseconds(200));
    log::info(log::format("live view: %ld frames dropped for slow clients", status_server->frames_dropped()));
  }
  return status;
}

}  // namespace tasksync
