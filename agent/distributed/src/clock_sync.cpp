#include "tasksync/distributed/clock_sync.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "tasksync/distributed/input_validator.hpp"
#include "tasksync/distributed/process_options.hpp"
#include "tasksync/distributed/wire.hpp"

namespace tasksync {
namespace {

using transport::Channel;

/// Collects the reply to the one probe in flight; every message passes the validator first.
class ReplySink final : public transport::Sink {
 public:
  explicit ReplySink(wire::ControlValidator& validator) : validator_(validator) {}
  void expect(std::uint32_t agent, std::uint32_t seq) {
    agent_ = agent;
    seq_ = seq;
    replied = false;
  }
  void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) override {
    const std::int64_t t4 = arrival_ns;  // the reply's arrival is part of the round trip
    wire::RunControlMsg m;
    if (!validator_.check(key, bytes, m) || key != agent_ || m.kind() != wire::RunControlMsg::CLOCK_REPLY ||
        m.probe_seq() != seq_) {
      return;  // READY, our own probe, or a stale reply
    }
    exchange = {m.probe_t1_ns(), m.probe_t2_ns(), m.probe_t3_ns(), t4};
    replied = true;
  }
  bool replied = false;
  ClockExchange exchange;

 private:
  wire::ControlValidator& validator_;
  std::uint32_t agent_ = 0, seq_ = 0;
};

}  // namespace

double ClockExchange::offset() const {
  return (static_cast<double>(t2 - t1) + static_cast<double>(t3 - t4)) * 0.5e-9;
}

double ClockExchange::round_trip() const { return static_cast<double>((t4 - t1) - (t3 - t2)) * 1e-9; }

void ClockEstimate::add(const ClockExchange& e) {
  ++exchanges;
  if (!(e.round_trip() >= round_trip)) {  // also replaces the initial NaN
    offset = e.offset();
    round_trip = e.round_trip();
  }
}

bool clock_offset_suspect(const ClockEstimate& e, double latency) {
  const double magnitude = std::abs(e.offset);
  return magnitude > 0.5 * e.round_trip && magnitude > kClockOffsetWarnFraction * std::abs(latency);
}

std::vector<ClockEstimate> probe_clocks(transport::Transport& net, const std::string& run_id,
                                        wire::ControlValidator& validator, const std::vector<std::uint32_t>& ids,
                                        const ClockProbeOptions& options) {
  std::vector<ClockEstimate> estimates(ids.size());
  std::vector<int> misses(ids.size(), 0);
  ReplySink sink(validator);
  std::uint32_t seq = 0;
  for (int round = 0; round < options.rounds; ++round) {
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (misses[i] >= 2) continue;
      sink.expect(ids[i], ++seq);
      wire::RunControlMsg probe;
      probe.set_kind(wire::RunControlMsg::CLOCK_PROBE);
      probe.set_agent(ids[i]);
      probe.set_run_id(run_id);
      probe.set_probe_seq(seq);
      probe.set_probe_t1_ns(realtime_ns());  // stamped just before the send, which the round trip includes
      net.publish(Channel::kControl, wire::control_key(probe), wire::encode_control(probe));
      net.flush();
      const auto give_up_at = std::chrono::steady_clock::now() + options.reply_timeout;
      while (!sink.replied && std::chrono::steady_clock::now() < give_up_at) {
        net.wait(std::chrono::milliseconds(5));
        net.take(Channel::kStatus, sink);
      }
      if (sink.replied) {
        estimates[i].add(sink.exchange);
        misses[i] = 0;
      } else {
        ++misses[i];
      }
    }
  }
  return estimates;
}

SummaryAdditions clock_summary(const Scenario& s, const std::vector<ClockEstimate>& clocks, bool probed,
                               const std::vector<LinkResult>& links, std::vector<std::string>& warnings) {
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); };
  const auto ms = [](double seconds) {
    char text[32];
    std::snprintf(text, sizeof text, "%.3f ms", seconds * 1e3);
    return std::string(text);
  };
  SummaryAdditions out;
  std::vector<std::vector<double>> agent_latency(s.agents.size());
  for (std::size_t k = 0; k < s.links.size(); ++k) {
    const LinkSpec& link = s.links[k];
    // Receiver's stamp minus sender's: the true latency plus (offset_to - offset_from).
    const double correction = clocks[link.to].offset - clocks[link.from].offset;
    const std::array<double, 3> raw{links[k].latency_p50, links[k].latency_p99, links[k].latency_max};
    out.links.push_back({{"clock_offset_correction", number(correction)},
                         {"network_latency_corrected_p50", number(raw[0] - correction)},
                         {"network_latency_corrected_p99", number(raw[1] - correction)},
                         {"network_latency_corrected_max", number(raw[2] - correction)}});
    if (std::isfinite(raw[0] - correction)) {
      agent_latency[link.from].push_back(raw[0] - correction);
      agent_latency[link.to].push_back(raw[0] - correction);
    }
  }
  for (std::size_t i = 0; i < s.agents.size(); ++i) {
    const ClockEstimate& c = clocks[i];
    const std::string id = std::to_string(s.agents[i].id);
    std::vector<double>& l = agent_latency[i];
    std::sort(l.begin(), l.end());
    const double typical = l.empty() ? NAN : l[l.size() / 2];  // median one-way latency of its links
    const bool suspect = clock_offset_suspect(c, typical);
    out.agents[id] = {{"clock_offset_s", number(c.offset)},
                      {"clock_offset_rtt_s", number(c.round_trip)},
                      {"clock_offset_exchanges", c.exchanges},
                      {"clock_offset_warning", suspect}};
    if (probed && c.exchanges == 0) {
      warnings.push_back("agent " + id + " answered no clock probe: its clock offset is unknown");
    } else if (suspect) {
      warnings.push_back("agent " + id + "'s clock is " + (c.offset > 0 ? "+" : "") + ms(c.offset) +
                         " off the coordinator's (+-" + ms(c.round_trip / 2) + "), more than " +
                         std::to_string(static_cast<int>(kClockOffsetWarnFraction * 100)) +
                         " % of its links' one-way latency (" + ms(typical) +
                         "): their network_latency_* are off by as much (network_latency_corrected_* are not) and "
                         "its t = 0 starts that much apart; synchronize the clocks (chrony or PTP, docs/deploy.md)");
    }
  }
  return out;
}

wire::RunControlMsg clock_reply(const wire::RunControlMsg& probe, std::int64_t t2_ns, std::int64_t t3_ns) {
  wire::RunControlMsg reply;
  reply.set_kind(wire::RunControlMsg::CLOCK_REPLY);
  reply.set_agent(probe.agent());
  reply.set_run_id(probe.run_id());
  reply.set_probe_seq(probe.probe_seq());
  reply.set_probe_t1_ns(probe.probe_t1_ns());
  reply.set_probe_t2_ns(t2_ns);
  reply.set_probe_t3_ns(t3_ns);
  return reply;
}

}  // namespace tasksync
