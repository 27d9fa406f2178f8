// The agent process over the in-memory bus, without DDS: the run protocol (READY once matched,
// START, RUNNING, STOP), the virtual clock's wait for each sample, a silent neighbour under both
// clocks, draining, and an agent that joins a running group. The rest of the group is played
// on the bus: a coordinator, and in-neighbours whose outputs are those of the in-process
// simulation, each step released once the agent under test has published the same step. Last,
// over real Cyclone DDS on loopback: the leader of an operator run restarted mid-run.

#include "tasksync/distributed/agent_process.hpp"

#include <gtest/gtest.h>

#include <numeric>
#include <optional>
#include <regex>

#include "runtime/run_helpers.hpp"
#include "tasksync/transport/dds_transport.hpp"
#include "tasksync/transport/memory_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

/// Every agent's output and telemetry at every step, as `sim` computes them.
struct Reference {
  std::vector<std::vector<OutputSample>> outputs;      ///< [step][agent index]
  std::vector<std::vector<StepTelemetry>> telemetry;  ///< [step][agent index]

  explicit Reference(const Scenario& s) {
    std::vector<std::unique_ptr<AgentNode>> nodes;
    for (std::size_t i = 0; i < s.agents.size(); ++i) nodes.push_back(std::make_unique<AgentNode>(s, static_cast<int>(i), Pacing::kLockStep));
    outputs.assign(s.steps() + 1, std::vector<OutputSample>(nodes.size()));
    telemetry.assign(s.steps() + 1, std::vector<StepTelemetry>(nodes.size()));
    for (long k = 0; k <= s.steps(); ++k) {
      for (std::size_t i = 0; i < nodes.size(); ++i) EXPECT_EQ(nodes[i]->begin_step(k, outputs[k][i]), StepStatus::kOk);
      for (auto& node : nodes) node->receive_all(outputs[k]);
      for (std::size_t i = 0; i < nodes.size(); ++i) nodes[i]->finish_step(k, k == s.steps(), telemetry[k][i]);
    }
  }
};

/// The rest of the group of the agent at `index`, acting whenever that agent takes or waits.
class Group {
 public:
  Group(const Scenario& s, int index, const Reference& reference, transport::MemoryBus& bus,
        bool neighbours_now = true)
      : s_(s), graph_(s.graph()), index_(index), id_(s.agents[index].id), reference_(reference), bus_(bus),
        coordinator_(bus.connect({0})) {  // the coordinator reads no outputs
    if (neighbours_now) connect_neighbours();
    bus.set_peers([this] { act(); });
    bus.set_clock([this] { return transit_ns ? arrival_ns_ : realtime_ns(); });
  }

  void connect_neighbours() { neighbours_ = bus_.connect({static_cast<std::uint32_t>(id_)}); }

  // What the group does.
  std::optional<std::int64_t> start_at_once;  ///< publish START before any READY, t = 0 then
  std::int64_t start_lead_ns = 0;             ///< START on READY: t = 0 this far ahead
  int silent_sender = 0;                      ///< this in-neighbour sends nothing from silent_from on
  long silent_from = -1;
  long stop_after = -1;                       ///< STOP once telemetry of this step arrived
  int connect_neighbours_after = -1;          ///< hook runs before the neighbours appear
  /// The neighbours' samples arrive (the bus's clock) this long after their wall stamp [ns].
  std::optional<std::int64_t> transit_ns;

  // What the group saw.
  int runs = 0;
  int ready_at_run = -1;  ///< the hook run in which READY arrived
  std::optional<std::int64_t> running_start_wall_ns;
  std::vector<StepTelemetry> steps;
  std::optional<wire::AgentReportMsg> report;
  std::vector<int> output_batches;  ///< samples in each output message of the agent

 private:
  void act() {
    ++runs;
    if (!neighbours_ && runs > connect_neighbours_after) connect_neighbours();
    if (start_at_once && !start_sent_) publish_control(wire::RunControlMsg::START, *start_at_once);
    take_control();
    take_telemetry();
    if (stop_after >= 0 && !stop_sent_ && !steps.empty() && steps.back().step >= stop_after) {
      publish_control(wire::RunControlMsg::STOP, 0, "operator");
    }
    if (neighbours_) release_neighbours();
  }

  void publish_control(wire::RunControlMsg::Kind kind, std::int64_t start_wall_ns = 0, const std::string& reason = "") {
    wire::RunControlMsg m;
    m.set_kind(kind);
    m.set_run_id("default");
    m.set_start_wall_ns(start_wall_ns);
    m.set_reason(reason);
    coordinator_->publish(Channel::kControl, 0, wire::encode_control(m));
    (kind == wire::RunControlMsg::STOP ? stop_sent_ : start_sent_) = true;
  }

  struct Messages final : transport::Sink {
    std::vector<std::vector<std::uint8_t>> got;
    void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override { got.emplace_back(bytes.begin(), bytes.end()); }
  };

  void take_control() {
    Messages control;
    coordinator_->take(Channel::kStatus, control);
    for (const auto& bytes : control.got) {
      wire::RunControlMsg m;
      ASSERT_TRUE(wire::decode_control(bytes, m));
      if (m.kind() == wire::RunControlMsg::READY && m.agent() == static_cast<std::uint32_t>(id_)) {
        ready_at_run = runs;
        if (!start_sent_) publish_control(wire::RunControlMsg::START, realtime_ns() + start_lead_ns);
      }
      if (m.kind() == wire::RunControlMsg::RUNNING) running_start_wall_ns = m.start_wall_ns();
    }
  }

  void take_telemetry() {
    Messages telemetry;
    coordinator_->take(Channel::kTelemetry, telemetry);
    for (const auto& bytes : telemetry.got) {
      ASSERT_TRUE(wire::parse_telemetry(bytes, codec_));
      if (codec_.telemetry.has_report()) {
        report = codec_.telemetry.report();
        if (!stop_sent_) publish_control(wire::RunControlMsg::STOP, 0, "ok");
        continue;
      }
      for (const wire::StepTelemetryMsg& m : codec_.telemetry.batch().steps()) {
        StepTelemetry step;
        ASSERT_TRUE(wire::decode_step(m, s_, graph_, step));
        steps.push_back(step);
      }
    }
  }

  /// The in-neighbours' step j once the agent has published step j, one take or wait later: a
  /// step that needs its neighbours' sample of the same step waits for it.
  void release_neighbours() {
    struct Newest final : transport::Sink {
      long step = -1;
      std::vector<int> batches;  ///< samples per message
      void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override {
        wire::OutputBatchMsg m;
        ASSERT_TRUE(m.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())));
        batches.push_back(m.samples_size());
        for (const wire::AgentOutputMsg& sample : m.samples()) step = std::max(step, static_cast<long>(sample.step()));
      }
    } newest;
    const long due = std::min(agent_newest_, s_.steps());
    neighbours_->take(Channel::kOutput, newest);
    agent_newest_ = std::max(agent_newest_, newest.step);
    output_batches.insert(output_batches.end(), newest.batches.begin(), newest.batches.end());
    if (due < 0) return;
    if (released_ < 0) released_ = due;  // a joining agent's group is at its step already
    for (; released_ <= due; ++released_) {
      for (const int link : graph_.incoming(index_)) {
        const OutputSample& out = reference_.outputs[released_][s_.links[link].from];
        if (out.sender == silent_sender && released_ >= silent_from) continue;
        const std::int64_t wall_ns = realtime_ns();
        if (transit_ns) arrival_ns_ = wall_ns + *transit_ns;
        neighbours_->publish(Channel::kOutput, static_cast<std::uint32_t>(out.sender),
                             wire::encode_output(out, wall_ns, codec_));
      }
    }
  }

  const Scenario& s_;
  const CommunicationGraph graph_;
  int index_, id_;
  const Reference& reference_;
  transport::MemoryBus& bus_;
  std::unique_ptr<transport::MemoryTransport> coordinator_, neighbours_;
  bool start_sent_ = false, stop_sent_ = false;
  long released_ = -1, agent_newest_ = -1;
  std::int64_t arrival_ns_ = 0;  ///< what the bus stamps, while transit_ns is set
  wire::Codec codec_;
};

/// Agent 1 of a shipped scenario (the paper's ring: it hears agents 2 and 4), on `clock`.
struct Fixture {
  Fixture(const std::string& scenario, std::vector<std::string> overrides, Clock clock)
      : s(load_scenario(test::scenario_path(scenario), overrides)), reference(s) {
    options.clock = clock;
    options.timeout = std::chrono::seconds(5);
  }
  /// The agent's endpoint, subscribed to its in-neighbours in link order, as run_agent does.
  std::unique_ptr<transport::MemoryTransport> agent_endpoint() {
    std::vector<std::uint32_t> senders;
    for (const int link : s.graph().incoming(0)) senders.push_back(static_cast<std::uint32_t>(s.agents[s.links[link].from].id));
    return bus.connect(senders);
  }
  Scenario s;
  Reference reference;
  ProcessOptions options;
  transport::MemoryBus bus;
};

TEST(AgentProcess, SendsReadyOnceMatchedAndStartsOnStart) {
  Fixture f("paper-sim-sync.yaml", {"duration=0.05"}, Clock::kVirtual);
  auto net = f.agent_endpoint();
  Group group(f.s, 0, f.reference, f.bus, /*neighbours_now=*/false);
  group.connect_neighbours_after = 3;  // only the coordinator is there for three waits
  AgentProcess agent(f.s, f.options, 0, *net);
  ASSERT_TRUE(agent.await_start());
  EXPECT_GT(group.ready_at_run, 3);
  ASSERT_TRUE(agent.enter());
  EXPECT_EQ(agent.first_step(), 0);
  net->wait(std::chrono::milliseconds(0));  // the group takes what the agent sent
  EXPECT_TRUE(group.running_start_wall_ns.has_value());  // RUNNING, for a restarted coordinator
}

/// The agent's telemetry as the group received it equals `sim`'s, bit for bit.
void expect_steps_as_sim(const Group& group, const Fixture& f) {
  ASSERT_EQ(group.steps.size(), static_cast<std::size_t>(f.s.steps() + 1));
  for (long k = 0; k <= f.s.steps(); ++k) {
    const StepTelemetry& got = group.steps[k];
    const StepTelemetry& want = f.reference.telemetry[k][0];
    ASSERT_EQ(got.step, k);
    ASSERT_EQ(got.x, want.x) << "step " << k;
    ASSERT_EQ(got.tau, want.tau) << "step " << k;
    ASSERT_EQ(got.theta_hat, want.theta_hat) << "step " << k;
    ASSERT_EQ(got.effective_delay, want.effective_delay) << "step " << k;
  }
}

// Without delays each step needs its neighbours' samples of the same step, which the group sends
// only once the agent waits: every step's wait ends when they arrive, and the agent computes
// exactly what `sim` computes.
TEST(AgentProcess, VirtualClockWaitsForEachSampleAndStepsAsSim) {
  Fixture f("paper-sim-sync.yaml", {"duration=0.5"}, Clock::kVirtual);
  auto net = f.agent_endpoint();
  Group group(f.s, 0, f.reference, f.bus);
  AgentProcess agent(f.s, f.options, 0, *net);
  EXPECT_EQ(agent.run(), 0) << agent.report().error();
  EXPECT_GE(group.runs, f.s.steps() + 1);  // a take per step at least
  expect_steps_as_sim(group, f);
  ASSERT_TRUE(group.report.has_value());
  EXPECT_TRUE(group.report->ok());
  EXPECT_EQ(group.report->sent(), static_cast<std::uint64_t>(f.s.steps() + 1));
  // Zero-delay links keep lock-step: every output goes alone, at once.
  EXPECT_EQ(group.output_batches, std::vector<int>(f.s.steps() + 1, 1));
}

// With delays a sender holds back as many outputs as its outgoing links' smallest delay allows
// (here 0.1 s: 99 steps, capped at kMaxOutputBatch), and publishes them before it waits and at
// the end; its neighbours get every step, and it computes what `sim` computes.
TEST(AgentProcess, VirtualClockBatchesOutputsAsTheDelaysAllow) {
  Fixture f("paper-sim-delay25.yaml", {"duration=1"}, Clock::kVirtual);
  // The smallest delay out of agent 1 (links 1 -> 2 and 1 -> 4), from the scenario's numbers:
  // offset - amplitude; a receiver at step k needs the sample of step k - floor(T / dt) + 1.
  double smallest = INFINITY;
  for (const LinkSpec& l : f.s.links) {
    if (l.from == 0) smallest = std::min(smallest, l.delay().offset() - std::abs(l.delay().terms().at(0).amplitude));
  }
  const long batch = std::min<long>(kMaxOutputBatch, std::lround(smallest / f.s.dt) - 1);
  ASSERT_EQ(batch, kMaxOutputBatch);
  auto net = f.agent_endpoint();
  Group group(f.s, 0, f.reference, f.bus);
  AgentProcess agent(f.s, f.options, 0, *net);
  EXPECT_EQ(agent.run(), 0) << agent.report().error();
  expect_steps_as_sim(group, f);
  const long samples = std::accumulate(group.output_batches.begin(), group.output_batches.end(), 0L);
  EXPECT_EQ(samples, f.s.steps() + 1);
  EXPECT_LE(*std::max_element(group.output_batches.begin(), group.output_batches.end()), batch);
  // Full batches but for a few waits early on (step 0 needs the neighbours' step 0, which the
  // group sends once the agent has sent its own) and the end.
  const long messages = static_cast<long>(group.output_batches.size());
  EXPECT_GE(messages, (f.s.steps() + 1 + batch - 1) / batch);
  EXPECT_LE(messages, (f.s.steps() + 1) / batch + 4);
}

// With the paper's delays the last step needs samples sent T earlier: the neighbours' last ones
// arrive after it, and draining takes them, so the link counts are complete.
TEST(AgentProcess, DrainTakesTheNeighboursLastSamples) {
  Fixture f("paper-sim-delay25.yaml", {"duration=1"}, Clock::kVirtual);
  auto net = f.agent_endpoint();
  Group group(f.s, 0, f.reference, f.bus);
  AgentProcess agent(f.s, f.options, 0, *net);
  ASSERT_TRUE(agent.await_start());
  ASSERT_TRUE(agent.enter());
  agent.run_steps();
  ASSERT_TRUE(agent.ok()) << agent.report().error();
  EXPECT_FALSE(agent.node().has_received_through(f.s.steps()));
  agent.drain();
  EXPECT_TRUE(agent.node().has_received_through(f.s.steps()));
  agent.send_report();
  agent.linger();
  expect_steps_as_sim(group, f);
  ASSERT_TRUE(group.report.has_value());
  ASSERT_EQ(group.report->links_size(), 2);
  for (const wire::LinkStatsMsg& link : group.report->links()) {
    EXPECT_EQ(link.received(), static_cast<std::uint64_t>(f.s.steps() + 1)) << link.from();
    EXPECT_EQ(link.invalid(), 0u);
  }
}

// Under the virtual clock a neighbour that falls silent stops the run at the first step that
// needs a sample it never sent, named, once the timeout has passed; the report still goes out.
TEST(AgentProcess, SilentNeighbourStopsTheVirtualClockAtTheStepThatNeedsIt) {
  Fixture f("paper-sim-delay25.yaml", {"duration=2"}, Clock::kVirtual);  // T_21 is 0.6 - 1.1 s
  f.options.timeout = std::chrono::seconds(1);
  auto net = f.agent_endpoint();
  Group group(f.s, 0, f.reference, f.bus);
  group.silent_sender = 2;
  group.silent_from = 300;
  AgentProcess agent(f.s, f.options, 0, *net);
  EXPECT_EQ(agent.run(), 1);
  std::smatch m;
  const std::string error = agent.report().error();
  ASSERT_TRUE(std::regex_match(error, m, std::regex("step (\\d+): no neighbour sample for 1 s"))) << error;
  // Link 2 -> 1 at step k reads r_2 at k dt - T(k dt): the failing step is the first whose read
  // needs step 300 or later (interpolation needs the sample after the read time).
  const long k = std::stol(m[1]);
  const LinkSpec& link = f.s.links[f.s.graph().incoming(0)[0]];
  ASSERT_EQ(f.s.agents[link.from].id, 2);
  const auto reads_at = [&](long step) { return step * f.s.dt - link.delay().at(step * f.s.dt); };
  EXPECT_GT(reads_at(k), 299 * f.s.dt - 1e-12);
  EXPECT_LE(reads_at(k - 1), 299 * f.s.dt + 1e-12);
  ASSERT_TRUE(group.report.has_value());
  EXPECT_FALSE(group.report->ok());
  EXPECT_EQ(group.report->error(), error);
}

// In real time a silent neighbour's edge holds, fades and is dropped by the failure policy, in
// control time: a missed deadline once its data is 50 ms old, dropped at 500 ms; the run goes on.
TEST(AgentProcess, SilentNeighbourIsDroppedInRealTime) {
  Fixture f("paper-sim-sync.yaml", {"duration=1"}, Clock::kRealtime);
  auto net = f.agent_endpoint();
  Group group(f.s, 0, f.reference, f.bus);
  group.start_lead_ns = 50'000'000;
  group.silent_sender = 2;
  group.silent_from = 300;  // its last sample is t = 0.299 s
  AgentProcess agent(f.s, f.options, 0, *net);
  EXPECT_EQ(agent.run(), 0) << agent.report().error();
  ASSERT_TRUE(group.report.has_value());
  const wire::LinkStatsMsg& from_2 = group.report->links(0);
  ASSERT_EQ(from_2.from(), 2u);
  ASSERT_GE(from_2.health().events_size(), 2);
  const wire::LinkEventMsg& missed = from_2.health().events(0);
  const wire::LinkEventMsg& dropped = from_2.health().events(1);
  EXPECT_EQ(missed.kind(), wire::LinkEventMsg::DEADLINE_MISSED);
  EXPECT_NEAR(missed.t(), 0.299 + f.s.failure.deadline, 1.5e-3);
  EXPECT_EQ(dropped.kind(), wire::LinkEventMsg::DROPPED);
  EXPECT_EQ(dropped.cause(), wire::LinkEventMsg::STALE);
  EXPECT_NEAR(dropped.t(), 0.299 + f.s.failure.drop_after, 1.5e-3);
  EXPECT_EQ(group.report->links(1).health().dropped(), 0u);  // agent 4 kept sending
  EXPECT_TRUE(group.report->has_loop());
  EXPECT_EQ(group.report->loop().steps(), static_cast<std::uint64_t>(f.s.steps() + 1));
}

// A sample's latency is its arrival stamp minus its wall stamp, under both clocks: not the time
// the agent takes it, which in real time is at its next step.
TEST(AgentProcess, LatencyIsArrivalMinusPublish) {
  constexpr std::int64_t kTransitNs = 250'000;
  for (const Clock clock : {Clock::kRealtime, Clock::kVirtual}) {
    Fixture f("paper-sim-sync.yaml", {"duration=0.2"}, clock);
    auto net = f.agent_endpoint();
    Group group(f.s, 0, f.reference, f.bus);
    group.start_lead_ns = 20'000'000;
    group.transit_ns = kTransitNs;
    AgentProcess agent(f.s, f.options, 0, *net);
    EXPECT_EQ(agent.run(), 0) << agent.report().error();
    ASSERT_TRUE(group.report.has_value());
    ASSERT_EQ(group.report->links_size(), 2);
    for (const wire::LinkStatsMsg& link : group.report->links()) {
      EXPECT_EQ(link.received(), static_cast<std::uint64_t>(f.s.steps() + 1)) << link.from();
      // DelayStatistics keeps the max exactly and quantiles to its bins' resolution.
      EXPECT_DOUBLE_EQ(link.latency_max(), kTransitNs * 1e-9) << link.from();
      EXPECT_NEAR(link.latency_p50(), kTransitNs * 1e-9, 0.03 * kTransitNs * 1e-9) << link.from();
      EXPECT_NEAR(link.latency_p99(), kTransitNs * 1e-9, 0.03 * kTransitNs * 1e-9) << link.from();
      EXPECT_EQ(link.health().dds_arrivals_overflowed(), 0u);
    }
  }
}

// STOP is taken at the next control take: every 64 steps while stepping, and at once in a
// virtual-clock wait.
TEST(AgentProcess, StopFromTheCoordinatorEndsTheRunAtTheNextControlTake) {
  for (const char* scenario : {"paper-sim-sync.yaml", "paper-sim-delay25.yaml"}) {
    Fixture f(scenario, {"duration=1"}, Clock::kVirtual);
    auto net = f.agent_endpoint();
    Group group(f.s, 0, f.reference, f.bus);
    group.stop_after = 100;  // seen with the batch of steps 100-119, in step 120
    AgentProcess agent(f.s, f.options, 0, *net);
    EXPECT_EQ(agent.run(), 1);
    EXPECT_EQ(agent.report().error(), "stopped by the coordinator: operator");
    // Without delays step 120 waits for its neighbours' step 120; with them it need not wait.
    const long stopped_at = std::string(scenario) == "paper-sim-sync.yaml" ? 120 : 128;
    EXPECT_EQ(agent.next_step(), stopped_at) << scenario;
    net->wait(std::chrono::milliseconds(0));  // the group takes what the agent sent last
    EXPECT_EQ(group.steps.back().step, stopped_at - 1) << scenario;
  }
}

// START before this agent's READY: it was restarted into a running group. In real time it joins
// at the group's current step with every edge dropped; the virtual clock refuses.
TEST(AgentProcess, LateJoinerCatchesUpInRealTimeAndIsRefusedUnderTheVirtualClock) {
  const std::int64_t started_ns = realtime_ns() - 300'000'000;  // 0.3 s ago
  {
    Fixture f("paper-sim-sync.yaml", {"duration=0.6"}, Clock::kRealtime);
    auto net = f.agent_endpoint();
    Group group(f.s, 0, f.reference, f.bus);
    group.start_at_once = started_ns;
    AgentProcess agent(f.s, f.options, 0, *net);
    ASSERT_TRUE(agent.await_start());
    ASSERT_TRUE(agent.enter());
    // 0.3 s late, plus 20 ms to set up, plus what this test took since.
    EXPECT_GE(agent.first_step(), 320);
    EXPECT_LT(agent.first_step(), 500);
    for (const IncomingLink& link : agent.node().links()) EXPECT_EQ(link.health().state(), LinkState::kDropped);
    agent.run_steps();
    ASSERT_TRUE(agent.ok()) << agent.report().error();
    net->wait(std::chrono::milliseconds(0));
    EXPECT_EQ(group.running_start_wall_ns, started_ns);
    ASSERT_FALSE(group.steps.empty());
    EXPECT_EQ(group.steps.front().step, agent.first_step());
    EXPECT_EQ(group.steps.back().step, f.s.steps());
  }
  {
    Fixture f("paper-sim-sync.yaml", {"duration=0.6"}, Clock::kVirtual);
    auto net = f.agent_endpoint();
    Group group(f.s, 0, f.reference, f.bus);
    group.start_at_once = started_ns - 3'000'000'000;
    AgentProcess agent(f.s, f.options, 0, *net);
    ASSERT_TRUE(agent.await_start());
    EXPECT_FALSE(agent.enter());
    EXPECT_NE(agent.report().error().find("a restarted agent cannot rejoin"), std::string::npos) << agent.report().error();
  }
}

// The participant lease (docs/transport.md, Many processes on one host): 5 s up to 19 agents,
// then 0.25 s per process, so that each process's share of the renewal traffic stays as at N = 20.
TEST(ProcessOptions, ParticipantLeaseGrowsWithTheGroupBeyondTwentyAgents) {
  EXPECT_EQ(participant_lease(4), kParticipantLease);
  EXPECT_EQ(participant_lease(19), kParticipantLease);
  EXPECT_DOUBLE_EQ(participant_lease(20), 5.25);
  EXPECT_DOUBLE_EQ(participant_lease(128), 32.25);
  for (std::size_t n = 20; n < 1024; ++n) {
    EXPECT_DOUBLE_EQ(participant_lease(n) / static_cast<double>(n + 1), participant_lease(20) / 21.0) << n;
  }
}


// The control topic keeps the newest sample per key for a late reader (transient-local, keep-last
// 1). The leader of an operator run restarted after START and operator commands were published
// must still find START: over real DDS, the commands' own key (the leader's) leaves key 0's START.
TEST(AgentProcess, RestartedLeaderOfAnOperatorRunFindsStartOverDds) {
  Fixture f("operator-target.yaml", {"duration=0.6"}, Clock::kRealtime);
  f.options.run_id = "operator_restart" + std::to_string(getpid());
  transport::DdsTransport coordinator(dds_options(f.options, {false, false, true, false}, {false, false, false, true}));
  wire::RunControlMsg start;
  start.set_kind(wire::RunControlMsg::START);
  start.set_run_id(f.options.run_id);
  const std::int64_t started_ns = realtime_ns() - 100'000'000;  // 0.1 s ago
  start.set_start_wall_ns(started_ns);
  coordinator.publish(Channel::kControl, wire::control_key(start), wire::encode_control(start));
  wire::RunControlMsg command;
  command.set_kind(wire::RunControlMsg::OPERATOR);
  command.set_run_id(f.options.run_id);
  command.set_agent(static_cast<std::uint32_t>(f.s.agents[f.s.operator_spec.agent].id));
  command.mutable_command()->set_active(true);
  for (const double p : {1.3, 0.95}) command.mutable_command()->add_target(p);
  coordinator.publish(Channel::kControl, wire::control_key(command), wire::encode_control(command));
  coordinator.flush();
  // The restarted leader: reads control, writes status (its READY), as run_agent's endpoint does.
  transport::DdsTransport net(dds_options(f.options, {false, false, false, true}, {false, false, true, false}));
  AgentProcess agent(f.s, f.options, f.s.operator_spec.agent, net);
  ASSERT_TRUE(agent.await_start()) << agent.report().error();
  ASSERT_TRUE(agent.enter());
  EXPECT_GE(agent.first_step(), 100);  // joined the running group, not started it
}

}  // namespace
}  // namespace tasksync
