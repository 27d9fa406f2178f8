#include "tasksync/distributed/coordinator.hpp"

#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <cmath>
#include <cstdio>
#include <memory>

#include "tasksync/distributed/clock_sync.hpp"
#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/distributed/security.hpp"
#include "tasksync/distributed/status_server.hpp"
#include "tasksync/distributed/wire.hpp"
#include "tasksync/runtime/run_recorder.hpp"
#include "tasksync/runtime/simulator.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

constexpr std::array<bool, transport::kChannelCount> kCoordinatorWrites{false, false, true};
constexpr std::array<bool, transport::kChannelCount> kCoordinatorReads{false, true, true};
/// An agent silent this long is taken to be down: the steps it owes are recorded without it,
/// and at the end it is named as lost.
constexpr auto kAgentLostAfter = std::chrono::seconds(2);
/// Changes of the live graph kept in summary.json (all are counted).
constexpr long kMaxGraphChanges = 256;
/// Lead of the real-time start over the START message, for it to reach every agent [ns].
constexpr std::int64_t kRealtimeStartLeadNs = 500'000'000;

/// Telemetry of the steps not yet complete, in a ring indexed by step (bounded by the agents'
/// largest lead over each other), plus the agents' final reports. A step that an agent never
/// sends (it was down) is recorded without it once it cannot come any more, and the gap is kept
/// (docs/reliability.md): when the ring is full, and in real time when the others are a second
/// ahead, or silent at the end.
class TelemetrySink final : public transport::Sink {
 public:
  TelemetrySink(const Scenario& s, RunRecorder& recorder, bool realtime)
      : s_(s), recorder_(recorder), n_(s.agents.size()), capacity_(history_capacity(s)), slots_(capacity_ * n_),
        has_(capacity_ * n_, false), filled_(capacity_, 0), reports_(n_), graph_(s.graph()), last_heard_(n_),
        gaps_(n_), realtime_(realtime), lag_(realtime ? std::min<long>(static_cast<long>(capacity_) - 1, std::lround(1.0 / s.dt))
                                 : static_cast<long>(capacity_)),
        live_(s.links.size(), -1) {
    effective_now.assign(s.links.size(), std::nan(""));
  }

  void on_message(std::uint32_t, std::span<const std::uint8_t> bytes) override {
    if (!wire::parse_telemetry(bytes, codec_)) {
      ++invalid;
      return;
    }
    if (codec_.telemetry.has_report()) {
      const wire::AgentReport& r = codec_.telemetry.report();
      const int index = wire::agent_index(s_, r.agent());
      if (index < 0) {
        ++invalid;
        return;
      }
      reports_[index] = r;
      last_heard_[index] = std::chrono::steady_clock::now();
      if (!r.ok() && failure.empty()) failure = "agent " + std::to_string(r.agent()) + ": " + r.error();
      return;
    }
    for (const wire::StepTelemetry& m : codec_.telemetry.batch().steps()) {
      if (wire::decode_step(m, s_, graph_, step_)) file(step_); else ++invalid;
    }
  }

  /// A restarted coordinator: the first steps it hears of set where recording starts.
  void resume() { resuming_ = true; }
  /// The first step recorded after resume() (0 without).
  long resumed_at() const { return resumed_at_; }

  /// Files one agent's step; records every step that is complete, in order.
  void file(const StepTelemetry& step) {
    if (step.status != StepStatus::kOk && failure.empty()) {
      failure = "agent " + std::to_string(step.agent) + ": " + describe(step.status);
    }
    if (resuming_ && !resume_from(step)) return;
    if (step.step < next_step) {
      if (step.step >= resumed_at_) ++dropped;  // before: what a restarted coordinator chose not to record
      return;
    }
    const int agent = wire::agent_index(s_, step.agent);
    last_heard_[agent] = std::chrono::steady_clock::now();
    newest_ = std::max(newest_, step.step);
    // Steps that far behind cannot complete any more.
    while (!resuming_ && next_step + lag_ <= newest_) record_next();
    const std::size_t slot = (step.step % capacity_) * n_ + agent;
    if (has_[slot]) {
      ++dropped;  // a second copy of a step
      return;
    }
    slots_[slot] = step;
    has_[slot] = true;
    const std::vector<int>& incoming = graph_.incoming(agent);
    for (std::size_t slot = 0; slot < incoming.size(); ++slot) {
      effective_now[incoming[slot]] = step.effective_delay[static_cast<int>(slot)];
      track_live_graph(incoming[slot], step.link_weight[static_cast<int>(slot)] > 0.0, step.t);
    }
    ++filled_[step.step % capacity_];
    while (!resuming_ && next_step <= newest_ && filled_[next_step % capacity_] == n_) record_next();
  }

  /// Real time: when the steps have not advanced for `quiet`, the agents that the next step still
  /// waits for have been silent as long, and every other agent has reported, records the rest
  /// of the run without them.
  void record_without_silent(long total_steps, std::chrono::steady_clock::duration quiet) {
    const auto now = std::chrono::steady_clock::now();
    if (resuming_ || next_step >= total_steps || next_step > newest_) return;
    const std::size_t ring = (next_step % capacity_) * n_;
    for (std::size_t a = 0; a < n_; ++a) {
      const bool waited_for = !has_[ring + a];
      if (waited_for && now - last_heard_[a] < quiet) return;
      if (!waited_for && !reports_[a]) return;
    }
    while (next_step <= newest_) record_next();
  }

  /// Agents without a final report that have sent nothing for `quiet`.
  std::vector<int> silent_without_report(std::chrono::steady_clock::duration quiet) const {
    std::vector<int> out;
    for (std::size_t a = 0; a < n_; ++a) {
      if (!reports_[a] && std::chrono::steady_clock::now() - last_heard_[a] >= quiet) out.push_back(static_cast<int>(a));
    }
    return out;
  }

  bool all_reported() const {
    for (const auto& r : reports_) {
      if (!r.has_value()) return false;
    }
    return true;
  }
  const std::vector<std::optional<wire::AgentReport>>& reports() const { return reports_; }
  /// Per agent (scenario order): the [from, to] control times of the steps recorded without it.
  const std::vector<std::vector<std::pair<double, double>>>& gaps() const { return gaps_; }
  /// summary.json's `live_graph`: the changes of the graph of links in use, and what is down.
  nlohmann::json live_graph() const {
    nlohmann::json down = nlohmann::json::array();
    for (std::size_t l = 0; l < s_.links.size(); ++l) {
      if (live_[l] == 0) down.push_back({s_.agents[s_.links[l].from].id, s_.agents[s_.links[l].to].id});
    }
    return {{"changes", graph_changes_}, {"changes_total", graph_changes_total_}, {"links_down_at_end", down}};
  }

  long next_step = 0;  ///< first step not yet recorded
  long invalid = 0, dropped = 0;
  std::string failure;
  std::vector<double> effective_now;  ///< per link: the newest T^ reported [s]

 private:
  /// A link goes out of use or back into it: the change is kept (the first kMaxGraphChanges),
  /// with whether the live graph is still strongly connected and balanced, and a warning when
  /// it is not.
  void track_live_graph(int link, bool live, double t) {
    int& state = live_[link];
    if (state == (live ? 1 : 0) || (state == -1 && !live)) return;
    const bool first_use = state == -1;
    state = live ? 1 : 0;
    if (first_use) return;
    std::vector<DirectedLink> in_use;
    for (std::size_t l = 0; l < s_.links.size(); ++l) {
      if (live_[l] != 0) in_use.push_back({s_.links[l].from, s_.links[l].to});
    }
    const CommunicationGraph graph(s_.agent_ids(), in_use);
    const auto disconnected = graph.connectivity_violation();
    const auto unbalanced = graph.balance_violation();
    const int from = s_.agents[s_.links[link].from].id, to = s_.agents[s_.links[link].to].id;
    if (graph_changes_total_++ < kMaxGraphChanges) {
      graph_changes_.push_back({{"t", t}, {"from", from}, {"to", to}, {"live", live},
                                {"strongly_connected", !disconnected}, {"balanced", !unbalanced}});
      if (disconnected) {
        std::fprintf(stderr, "coordinator: warning: t = %.3f s: link %d->%d %s; the live graph is not strongly connected: %s\n",
                     t, from, to, live ? "back" : "dropped", disconnected->c_str());
      }
    }
  }

  /// While resuming: notes where each agent is. Recording starts two telemetry batches past the
  /// furthest first step heard, from where every agent's batches arrive whole; it is settled once
  /// every agent has been heard from (or, in real time, kAgentLostAfter after the first). Returns
  /// whether `step` is at or past that start.
  bool resume_from(const StepTelemetry& step) {
    const int agent = wire::agent_index(s_, step.agent);
    const auto now = std::chrono::steady_clock::now();
    if (first_heard_.empty()) {
      first_heard_.assign(n_, -1);
      resume_started_ = now;
    }
    if (first_heard_[agent] < 0) first_heard_[agent] = step.step;
    const long furthest = *std::max_element(first_heard_.begin(), first_heard_.end());
    const long start = std::min(s_.steps(), furthest + 2 * wire::kStepsPerTelemetryBatch);
    for (; next_step < start; ++next_step) {  // what was kept of steps now before the start
      const std::size_t ring = (next_step % capacity_) * n_;
      std::fill(has_.begin() + static_cast<long>(ring), has_.begin() + static_cast<long>(ring + n_), false);
      filled_[next_step % capacity_] = 0;
    }
    resumed_at_ = next_step;
    const bool everyone = std::count(first_heard_.begin(), first_heard_.end(), -1) == 0;
    if (everyone || (realtime_ && now - resume_started_ > kAgentLostAfter)) resuming_ = false;
    return step.step >= next_step;
  }

  /// Records next_step with whatever arrived; an agent missing from it enters its gap.
  void record_next() {
    const std::size_t ring = (next_step % capacity_) * n_;
    const double t = next_step * s_.dt;
    for (std::size_t a = 0; a < n_; ++a) {
      if (has_[ring + a]) {
        has_[ring + a] = false;
        continue;
      }
      StepTelemetry& hole = slots_[ring + a];
      hole.agent = s_.agents[a].id;
      hole.step = next_step;
      hole.t = t;
      hole.xd = s_.trajectory.at(t).x;
      hole.present = false;
      auto& gaps = gaps_[a];
      if (!gaps.empty() && std::abs(gaps.back().second - (t - s_.dt)) < 0.5 * s_.dt) gaps.back().second = t;
      else gaps.emplace_back(t, t);
    }
    recorder_.record(std::span(slots_).subspan(ring, n_));
    filled_[next_step % capacity_] = 0;
    ++next_step;
  }

  const Scenario& s_;
  RunRecorder& recorder_;
  std::size_t n_, capacity_;
  std::vector<StepTelemetry> slots_;
  std::vector<bool> has_;  ///< per ring slot and agent: its step arrived
  std::vector<std::size_t> filled_;
  std::vector<std::optional<wire::AgentReport>> reports_;
  CommunicationGraph graph_;
  std::vector<std::chrono::steady_clock::time_point> last_heard_;  ///< per agent: its newest telemetry
  std::vector<std::vector<std::pair<double, double>>> gaps_;
  bool realtime_;
  long lag_;  ///< steps the newest may run ahead of the oldest incomplete one
  /// Per link: -1 not yet in use (run start), 1 in use (weight > 0 at its receiver), 0 dropped.
  std::vector<int> live_;
  nlohmann::json graph_changes_ = nlohmann::json::array();
  long graph_changes_total_ = 0;
  bool resuming_ = false;
  long resumed_at_ = 0;
  std::vector<long> first_heard_;  ///< while resuming: per agent, the first step heard, or -1
  std::chrono::steady_clock::time_point resume_started_;
  long newest_ = -1;
  wire::Codec codec_;
  StepTelemetry step_;
};

class ReadySink final : public transport::Sink {
 public:
  ReadySink(const Scenario& s, const std::string& run_id, bool realtime)
      : s_(s), validator(s, run_id, realtime, "coordinator"), ready(s.agents.size()) {}
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes) override {
    wire::RunControl m;
    if (!validator.check(key, bytes, m)) return;
    if (m.kind() == wire::RunControl::READY) ready[wire::agent_index(s_, m.agent())] = true;  // a known agent
    if (m.kind() == wire::RunControl::RUNNING) {
      running = true;
      running_start_wall_ns = m.start_wall_ns();
    }
  }
  std::string missing() const {
    std::string out;
    for (std::size_t i = 0; i < ready.size(); ++i) {
      if (!ready[i]) out += (out.empty() ? "" : ", ") + std::to_string(s_.agents[i].id);
    }
    return out;
  }

 private:
  const Scenario& s_;

 public:
  wire::ControlValidator validator;
  std::vector<bool> ready;
  /// An agent says the group runs already: this coordinator was restarted and resumes.
  bool running = false;
  std::int64_t running_start_wall_ns = 0;
};

void publish_control(transport::Transport& net, const std::string& run_id, wire::RunControl::Kind kind,
                     std::int64_t start_wall_ns = 0, const std::string& reason = "") {
  wire::RunControl m;
  m.set_kind(kind);
  m.set_run_id(run_id);
  m.set_start_wall_ns(start_wall_ns);
  m.set_reason(reason);
  net.publish(Channel::kControl, 0, wire::encode_control(m));
  net.flush();
}

/// The scenario index of link from -> to (agent ids), or -1.
int link_index(const Scenario& s, std::uint32_t from, std::uint32_t to) {
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    if (s.agents[s.links[k].from].id == static_cast<int>(from) && s.agents[s.links[k].to].id == static_cast<int>(to)) {
      return static_cast<int>(k);
    }
  }
  return -1;
}

/// The live view: JSON for /status, Prometheus text for /metrics.
std::pair<std::string, std::string> live_view(const std::string& target, const Scenario& s,
                                              const RunMetrics& metrics, const TelemetrySink& telemetry) {
  if (target == "/status") {
    nlohmann::json pairs = nlohmann::json::array(), agents = nlohmann::json::object(), links = nlohmann::json::array();
    for (const auto& p : metrics.pair_errors_now()) pairs.push_back({{"a", p.a}, {"b", p.b}, {"sync_error", p.error}});
    for (const auto& [id, e] : metrics.tracking_errors_now()) agents[std::to_string(id)] = {{"tracking_error", e}};
    for (std::size_t l = 0; l < s.links.size(); ++l) {
      const double d = telemetry.effective_now[l];
      links.push_back({{"from", s.agents[s.links[l].from].id}, {"to", s.agents[s.links[l].to].id},
                       {"effective_delay", std::isnan(d) ? nlohmann::json(nullptr) : nlohmann::json(d)}});
    }
    const nlohmann::json status = {{"scenario", s.name}, {"t", metrics.last_time()}, {"duration", s.duration},
                                   {"steps_recorded", telemetry.next_step}, {"worst_sync_error", metrics.worst_sync_error()},
                                   {"pairs", pairs}, {"agents", agents}, {"links", links},
                                   {"telemetry_dropped", telemetry.dropped}, {"telemetry_invalid", telemetry.invalid}};
    return {status.dump(2) + "\n", "application/json"};
  }
  if (target == "/metrics") {
    std::string out;
    auto gauge = [&out](const char* name, const char* help) {
      out += std::string("# HELP ") + name + " " + help + "\n# TYPE " + name + " gauge\n";
    };
    auto sample = [&out](const std::string& series, double value) {
      char number[32];
      std::snprintf(number, sizeof number, "%.9g", value);
      out += series + " " + number + "\n";
    };
    gauge("tasksync_time_seconds", "scenario time of the last recorded step");
    sample("tasksync_time_seconds", metrics.last_time());
    gauge("tasksync_sync_error_meters", "|X_b - X_a| of a neighbour pair at the last recorded step");
    for (const auto& p : metrics.pair_errors_now()) {
      sample("tasksync_sync_error_meters{a=\"" + std::to_string(p.a) + "\",b=\"" + std::to_string(p.b) + "\"}", p.error);
    }
    gauge("tasksync_tracking_error_meters", "|X - X_d| of an agent at the last recorded step");
    for (const auto& [id, e] : metrics.tracking_errors_now()) {
      sample("tasksync_tracking_error_meters{agent=\"" + std::to_string(id) + "\"}", e);
    }
    gauge("tasksync_link_effective_delay_seconds", "age of the sample the receiver's sync law used");
    for (std::size_t l = 0; l < s.links.size(); ++l) {
      if (std::isnan(telemetry.effective_now[l])) continue;
      sample("tasksync_link_effective_delay_seconds{from=\"" + std::to_string(s.agents[s.links[l].from].id) +
                 "\",to=\"" + std::to_string(s.agents[s.links[l].to].id) + "\"}",
             telemetry.effective_now[l]);
    }
    gauge("tasksync_telemetry_dropped", "telemetry samples the coordinator could not place");
    sample("tasksync_telemetry_dropped", static_cast<double>(telemetry.dropped));
    return {out, "text/plain; version=0.0.4"};
  }
  return {"", ""};
}

}  // namespace

int run_coordinator(const ProcessOptions& options, const std::filesystem::path& out_dir) {
  const auto wall_start = std::chrono::steady_clock::now();
  const Scenario scenario = load_scenario(options.scenario_file, options.overrides);
  const bool live = isatty(STDERR_FILENO);

  boost::asio::io_context io;
  bool interrupted = false;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) { interrupted = !ec; });

  transport::DdsTransport net(
      with_security(dds_options(options, kCoordinatorWrites, kCoordinatorReads), scenario, kCoordinatorIdentity));
  RunRecorder recorder(scenario, out_dir);
  const bool realtime = options.clock == Clock::kRealtime;
  TelemetrySink telemetry(scenario, recorder, realtime);
  ReadySink ready(scenario, options.run_id, options.clock == Clock::kRealtime);
  std::unique_ptr<StatusServer> status_server;
  if (options.status_port >= 0) {
    status_server = std::make_unique<StatusServer>(io, static_cast<unsigned short>(options.status_port),
                                            [&](const std::string& target) {
                                              return live_view(target, scenario, recorder.metrics(), telemetry);
                                            });
    std::fprintf(stderr, "coordinator: live view at http://127.0.0.1:%u/status and /metrics\n", status_server->port());
  }

  std::string failure;
  auto give_up_at = std::chrono::steady_clock::now() + options.timeout;
  while (!ready.missing().empty() && !ready.running && !interrupted) {
    net.wait(std::chrono::milliseconds(50));
    net.take(Channel::kControl, ready);
    io.poll();
    if (std::chrono::steady_clock::now() > give_up_at) {
      failure = "agents not ready after " + std::to_string(options.timeout.count()) + " s: " + ready.missing();
      break;
    }
  }
  std::vector<ClockEstimate> clocks(scenario.agents.size());
  std::int64_t start_wall_ns = 0;
  const bool resumed = ready.running;
  if (resumed) {
    // Restarted mid-run: no clock exchange, no START; collect from the next complete step on.
    start_wall_ns = ready.running_start_wall_ns;
    telemetry.resume();
    std::fprintf(stderr, "coordinator: the group is running already (START at wall time %.6f s): resuming\n",
                 static_cast<double>(start_wall_ns) * 1e-9);
  } else if (failure.empty() && !interrupted) {
    std::vector<std::uint32_t> ids;
    for (const AgentSpec& a : scenario.agents) ids.push_back(static_cast<std::uint32_t>(a.id));
    clocks = probe_clocks(net, options.run_id, ready.validator, ids);
    std::string offsets;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      char text[96];
      std::snprintf(text, sizeof text, "%sagent %u %+.3f ms (rtt %.3f ms)", i ? ", " : "", ids[i],
                    clocks[i].offset * 1e3, clocks[i].round_trip * 1e3);
      offsets += text;
    }
    std::fprintf(stderr, "coordinator: clock offsets against this host: %s\n", offsets.c_str());
    start_wall_ns = realtime_ns() + (options.clock == Clock::kRealtime ? kRealtimeStartLeadNs : 0);
    // The virtual clock does not read the start time; an agent that finds it long past knows it
    // was restarted into a running group.
    publish_control(net, options.run_id, wire::RunControl::START, start_wall_ns);
    // Scripts that act at a scenario time (deploy/netns/lan.sh's link cuts) read this line.
    std::fprintf(stderr, "coordinator: START%s at wall time %.6f s\n",
                 options.clock == Clock::kRealtime ? ": t = 0" : " (virtual clock)",
                 static_cast<double>(start_wall_ns) * 1e-9);
  }

  const long total_steps = scenario.steps() + 1;
  auto last_progress = std::chrono::steady_clock::now();
  long last_next = 0;
  give_up_at = std::chrono::steady_clock::now() + options.timeout;
  std::vector<int> lost;  ///< agents that never sent their final report
  while (failure.empty() && !interrupted) {
    if (telemetry.next_step >= total_steps) {
      if (telemetry.all_reported()) break;
      // An agent that died and did not come back sends no report: wait a while, then say so.
      if (realtime && !(lost = telemetry.silent_without_report(kAgentLostAfter)).empty()) break;
    }
    net.wait(std::chrono::milliseconds(50));
    net.take(Channel::kTelemetry, telemetry);
    io.poll();
    if (!telemetry.failure.empty()) failure = telemetry.failure;
    if (realtime) telemetry.record_without_silent(total_steps, kAgentLostAfter);
    const auto now = std::chrono::steady_clock::now();
    if (telemetry.next_step != last_next) {
      last_next = telemetry.next_step;
      give_up_at = now + options.timeout;
    } else if (now > give_up_at) {
      failure = "no progress for " + std::to_string(options.timeout.count()) + " s at step " +
                std::to_string(telemetry.next_step);
    }
    if (live && now - last_progress > std::chrono::milliseconds(200)) {
      last_progress = now;
      std::fprintf(stderr, "\r  t = %6.2f / %.2f s   worst sync error %.4f m   dropped %ld ",
                   recorder.metrics().last_time(), scenario.duration, recorder.metrics().worst_sync_error(),
                   telemetry.dropped);
    }
  }
  if (failure.empty() && !lost.empty()) {
    for (const int a : lost) {
      const auto& gaps = telemetry.gaps()[a];
      failure += (failure.empty() ? "" : "; ") + std::string("agent ") + std::to_string(scenario.agents[a].id) +
                 " sent no final report" +
                 (gaps.empty() ? "" : " (its telemetry stopped at t = " + std::to_string(gaps.back().first) + " s)");
    }
  }
  if (live) std::fprintf(stderr, "\r%70s\r", "");
  const std::string status = interrupted ? "incomplete" : failure.empty() ? "ok" : "failed";
  publish_control(net, options.run_id, wire::RunControl::STOP, 0, status);

  // Links and loop statistics from the agents' reports.
  nlohmann::json loops = nlohmann::json::object();
  // Input validation's drops that belong to no link (docs/reliability.md).
  nlohmann::json rejected_outputs = nlohmann::json::object();
  nlohmann::json rejected_control = {{"coordinator", ready.validator.rejected().to_json()}};
  nlohmann::json telemetry_unsent = nlohmann::json::object();
  std::vector<std::string> warnings;
  for (const auto& report : telemetry.reports()) {
    if (!report) continue;
    for (const wire::LinkStats& l : report->links()) {
      const int link = link_index(scenario, l.from(), l.to());
      if (link < 0) continue;
      LinkResult result = wire::get_link(l);
      const auto& sender = telemetry.reports()[scenario.links[link].from];
      result.sent = sender ? static_cast<long>(sender->sent()) : 0;
      recorder.set_link_result(link, result);
    }
    if (report->telemetry_unsent() > 0) {
      warnings.push_back("agent " + std::to_string(report->agent()) + " dropped " +
                         std::to_string(report->telemetry_unsent()) + " telemetry batches no coordinator took in time");
    }
    telemetry_unsent[std::to_string(report->agent())] = report->telemetry_unsent();
    if (report->has_loop()) {
      const wire::LoopStats& l = report->loop();
      loops[std::to_string(report->agent())] = {{"steps", l.steps()},
                                                {"deadline_misses", l.deadline_misses()},
                                                {"lateness_p50", l.lateness_p50()},
                                                {"lateness_p99", l.lateness_p99()},
                                                {"lateness_max", l.lateness_max()},
                                                {"sched_fifo", l.realtime_scheduling()}};
    }
    RejectCounts<SampleReject> outputs;
    outputs.add_named(report->outputs_rejected_unattributed());
    rejected_outputs[std::to_string(report->agent())] = outputs.to_json();
    RejectCounts<ControlReject> control;
    control.add_named(report->control_rejected());
    rejected_control[std::to_string(report->agent())] = control.to_json();
  }
  nlohmann::json run_keys = {{"mode", "run"},
                             {"clock", to_string(options.clock)},
                             {"status", status},
                             {"run_id", options.run_id},
                             {"telemetry_invalid", telemetry.invalid},
                             {"telemetry_dropped", telemetry.dropped}};
  if (!failure.empty()) run_keys["error"] = failure;
  if (interrupted) run_keys["error"] = "interrupted by a signal";
  if (!loops.empty()) run_keys["loop"] = loops;
  run_keys["rejected"] = {{"outputs_unattributed", rejected_outputs}, {"control", rejected_control}};
  if (options.clock == Clock::kRealtime && start_wall_ns > 0) run_keys["start_wall_time"] = start_wall_ns * 1e-9;
  run_keys["telemetry_unsent"] = telemetry_unsent;
  const SummaryAdditions additions = clock_summary(scenario, clocks, start_wall_ns > 0 && !resumed,
                                                   recorder.metrics().link_results(), warnings);
  nlohmann::json gaps = nlohmann::json::object();
  for (std::size_t a = 0; a < scenario.agents.size(); ++a) {
    if (telemetry.gaps()[a].empty()) continue;
    nlohmann::json intervals = nlohmann::json::array();
    for (const auto& [from, to] : telemetry.gaps()[a]) intervals.push_back({from, to});
    gaps[std::to_string(scenario.agents[a].id)] = intervals;
    warnings.push_back("agent " + std::to_string(scenario.agents[a].id) + ": " + std::to_string(intervals.size()) +
                       " telemetry gap(s), first from t = " + std::to_string(telemetry.gaps()[a].front().first) +
                       " s: the metrics leave those steps out");
  }
  for (const std::string& w : warnings) std::fprintf(stderr, "coordinator: warning: %s\n", w.c_str());
  run_keys["telemetry_gaps"] = gaps;
  run_keys["live_graph"] = telemetry.live_graph();
  run_keys["coordinator_gap"] = nullptr;
  if (resumed) {
    // What this coordinator never saw: from t = 0 to the step before its first record.
    run_keys["coordinator_gap"] = {0.0, (telemetry.resumed_at() - 1) * scenario.dt};
    warnings.push_back("this coordinator was restarted mid-run: it recorded from t = " +
                       std::to_string(telemetry.resumed_at() * scenario.dt) + " s on");
  }
  run_keys["warnings"] = warnings;
  recorder.finish(run_keys, std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count(),
                  additions);
  if (!failure.empty()) std::fprintf(stderr, "coordinator: run failed: %s\n", failure.c_str());
  return status == "ok" ? 0 : 1;
}

}  // namespace tasksync
