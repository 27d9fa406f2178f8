#include "tasksync/distributed/introspection.hpp"

#include "tasksync/log/log.hpp"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>
#include <cerrno>
#include <climits>
#include <cstdio>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>

#include "tasksync.pb.h"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {
namespace {

using transport::Channel;

/// How often a waiting `ps` or `echo` looks again [ms].
constexpr auto kPollPeriod = std::chrono::milliseconds(50);

/// A participant of no channel: it only looks at who else is on the domain.
transport::DdsTransport observer(const ProcessOptions& o) { return transport::DdsTransport(dds_options(o, {}, {})); }

/// Reads the given agents' output topics of one run as best-effort keep-last readers: whatever
/// the run's clock, the senders never wait for this reader, nor hold data for it.
std::unique_ptr<transport::DdsTransport> output_reader(const ProcessOptions& process, const std::string& run_id,
                                                       std::vector<std::uint32_t> agents) {
  ProcessOptions o = process;
  o.run_id = run_id;
  o.clock = Clock::kRealtime;  // best-effort, keep-last outputs
  transport::DdsOptions dds = dds_options(o, {}, {true, false, false, false});
  dds.output_subscriptions = std::move(agents);
  return std::make_unique<transport::DdsTransport>(dds);
}

std::vector<Announcement> announced(transport::DdsTransport& net, const std::string& run_id) {
  std::vector<Announcement> out;
  for (const std::string& text : net.peers_user_data()) {
    std::optional<Announcement> a = decode_announcement(text);
    if (a && (run_id.empty() || a->run_id == run_id)) out.push_back(std::move(*a));
  }
  return out;
}

/// An agent is past READY: a reader of its outputs can no longer count as one of the
/// neighbours it waits for before READY (which would let it start before they match).
bool past_ready(const Announcement& a) { return a.role == "agent" && (a.state == "running" || a.state == "done"); }

/// Calls `each` for every output sample of the messages taken.
class OutputSamples final : public transport::Sink {
 public:
  explicit OutputSamples(std::function<void(const wire::AgentOutputMsg&)> each) : each_(std::move(each)) {}
  void on_message(std::uint32_t, std::span<const std::uint8_t> bytes, std::int64_t) override {
    if (!batch_.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) return;  // not ours to judge: skipped
    for (const wire::AgentOutputMsg& sample : batch_.samples()) each_(sample);
  }

 private:
  std::function<void(const wire::AgentOutputMsg&)> each_;
  wire::OutputBatchMsg batch_;
};

std::string host_name() {
  char name[HOST_NAME_MAX + 1] = {};
  gethostname(name, sizeof name - 1);
  return name;
}

std::string numbers(const google::protobuf::RepeatedField<double>& values) {
  std::string out = "[";
  for (int i = 0; i < values.size(); ++i) {
    char number[32];
    std::snprintf(number, sizeof number, "%s%.9g", i ? ", " : "", values[i]);
    out += number;
  }
  return out + "]";
}

}  // namespace

Announcement announcement(const std::string& role, int id, const std::string& run_id, const std::string& state) {
  return {role, id, host_name(), static_cast<long>(getpid()), run_id, state};
}

std::string encode_announcement(const Announcement& a) {
  return nlohmann::json{{"tasksync",
                         {{"role", a.role}, {"id", a.id}, {"host", a.host}, {"pid", a.pid}, {"run_id", a.run_id},
                          {"state", a.state}}}}
      .dump();
}

std::optional<Announcement> decode_announcement(std::string_view user_data) {
  const nlohmann::json j = nlohmann::json::parse(user_data, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("tasksync") || !j["tasksync"].is_object()) return std::nullopt;
  const nlohmann::json& t = j["tasksync"];
  try {
    return Announcement{t.at("role").get<std::string>(), t.at("id").get<int>(),       t.at("host").get<std::string>(),
                        t.at("pid").get<long>(),         t.at("run_id").get<std::string>(), t.at("state").get<std::string>()};
  } catch (const nlohmann::json::exception&) {
    return std::nullopt;
  }
}

std::optional<Announcement> live_coordinator(transport::DdsTransport& net, const std::string& run_id,
                                             std::chrono::milliseconds window) {
  const std::string here = host_name();
  const auto live = [&](const Announcement& a) {
    if (a.role != "coordinator" || (a.state != "waiting" && a.state != "running")) return false;
    return a.host != here || kill(static_cast<pid_t>(a.pid), 0) == 0 || errno != ESRCH;
  };
  const auto until = std::chrono::steady_clock::now() + window;
  for (;;) {
    for (const Announcement& a : announced(net, run_id)) {
      if (live(a)) return a;
    }
    if (std::chrono::steady_clock::now() >= until) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

void refuse_live_run_id(transport::DdsTransport& net, const ProcessOptions& options) {
  const std::optional<Announcement> other = live_coordinator(net, options.run_id);
  if (!other) return;
  throw ConfigError("run id '" + options.run_id + "' is already live on DDS domain " + std::to_string(options.domain) +
                    ": its coordinator on host " + other->host + " (pid " + std::to_string(other->pid) + ") is " +
                    other->state + "; give this run another --run-id, or end that one first (tasksync ps --run-id " +
                    options.run_id + " lists its processes)");
}

void refuse_live_run_id(const ProcessOptions& options) {
  transport::DdsTransport net = observer(options);
  refuse_live_run_id(net, options);
}

int run_ps(const IntrospectionOptions& options) {
  transport::DdsTransport net = observer(options.process);
  std::this_thread::sleep_for(options.wait);  // discovery
  std::vector<Announcement> found = announced(net, options.run_id);
  std::sort(found.begin(), found.end(), [](const Announcement& a, const Announcement& b) {
    return std::tie(a.run_id, b.role, a.id) < std::tie(b.run_id, a.role, b.id);  // coordinator before agents
  });
  // The newest step of each agent past READY, from its own output topic, one run at a time.
  std::map<std::pair<std::string, int>, long> steps;
  std::map<std::string, std::vector<std::uint32_t>> running;
  for (const Announcement& a : found) {
    if (past_ready(a)) running[a.run_id].push_back(static_cast<std::uint32_t>(a.id));
  }
  for (const auto& [run_id, agents] : running) {
    const auto reader = output_reader(options.process, run_id, agents);
    OutputSamples sink([&, run = run_id](const wire::AgentOutputMsg& o) {
      long& step = steps[{run, static_cast<int>(o.sender())}];
      step = std::max(step, static_cast<long>(o.step()));
    });
    const auto give_up_at = std::chrono::steady_clock::now() + options.wait;
    const auto all_seen = [&, run = run_id, n = agents.size()] {
      return std::count_if(steps.begin(), steps.end(), [&](const auto& s) { return s.first.first == run; }) ==
             static_cast<long>(n);
    };
    while (!all_seen() && std::chrono::steady_clock::now() < give_up_at) {
      reader->wait(kPollPeriod);
      reader->take(Channel::kOutput, sink);
    }
  }
  const auto step_of = [&](const Announcement& a) -> std::optional<long> {
    const auto it = steps.find({a.run_id, a.id});
    if (a.role != "agent" || it == steps.end()) return std::nullopt;
    return it->second;
  };
  if (options.json) {
    nlohmann::ordered_json rows = nlohmann::ordered_json::array();
    for (const Announcement& a : found) {
      const std::optional<long> step = step_of(a);
      rows.push_back({{"run_id", a.run_id}, {"role", a.role}, {"id", a.id}, {"state", a.state},
                      {"step", step ? nlohmann::ordered_json(*step) : nlohmann::ordered_json(nullptr)},
                      {"host", a.host}, {"pid", a.pid}});
    }
    std::printf("%s\n", rows.dump(2).c_str());
    return 0;
  }
  std::printf("%-24s %-12s %4s %-9s %8s %-20s %8s\n", "RUN", "ROLE", "ID", "STATE", "STEP", "HOST", "PID");
  for (const Announcement& a : found) {
    const std::optional<long> step = step_of(a);
    std::printf("%-24s %-12s %4d %-9s %8s %-20s %8ld\n", a.run_id.c_str(), a.role.c_str(), a.id, a.state.c_str(),
                step ? std::to_string(*step).c_str() : "-", a.host.c_str(), a.pid);
  }
  return 0;
}

int run_echo(const IntrospectionOptions& options, int agent, long count) {
  boost::asio::io_context io;
  bool interrupted = false;
  boost::asio::signal_set signals(io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code& ec, int) { interrupted = !ec; });
  transport::DdsTransport net = observer(options.process);
  // The agent, once past READY (a reader before then could stand in for a neighbour's).
  const auto find = [&]() -> std::vector<Announcement> {
    std::vector<Announcement> matches;
    for (Announcement& a : announced(net, options.run_id)) {
      if (a.role == "agent" && a.id == agent) matches.push_back(std::move(a));
    }
    return matches;
  };
  const auto give_up_at = std::chrono::steady_clock::now() + options.wait;
  std::vector<Announcement> matches;
  while (!interrupted && std::chrono::steady_clock::now() < give_up_at) {
    matches = find();
    if (matches.size() > 1) {
      std::string runs;
      for (const Announcement& a : matches) runs += (runs.empty() ? "" : ", ") + a.run_id;
      throw ConfigError("agent " + std::to_string(agent) + " runs in several runs (" + runs + "): name one with --run-id");
    }
    if (matches.size() == 1 && past_ready(matches.front())) break;
    std::this_thread::sleep_for(kPollPeriod);
    io.poll();
  }
  if (interrupted) return 0;
  if (matches.size() != 1 || !past_ready(matches.front())) {
    log::error(log::format("no running agent %d on domain %u%s after %.1f s", agent, options.process.domain,
                           options.run_id.empty() ? "" : (" in run " + options.run_id).c_str(),
                           std::chrono::duration<double>(options.wait).count()));
    return 1;
  }
  const std::string run_id = matches.front().run_id;
  const auto reader = output_reader(options.process, run_id, {static_cast<std::uint32_t>(agent)});
  long printed = 0;
  OutputSamples sink([&](const wire::AgentOutputMsg& o) {
    if (count > 0 && printed >= count) return;
    ++printed;
    if (options.json) {
      const nlohmann::ordered_json line = {{"agent", o.sender()},     {"run_id", run_id},
                                   {"step", o.step()},        {"t", o.send_time()},
                                   {"wall_send_ns", o.wall_send_ns()},
                                   {"r", std::vector<double>(o.r().begin(), o.r().end())},
                                   {"x", std::vector<double>(o.x().begin(), o.x().end())}};
      std::printf("%s\n", line.dump().c_str());
    } else {
      std::printf("agent %u step %lu t %.3f s r %s x %s\n", o.sender(), static_cast<unsigned long>(o.step()),
                  o.send_time(), numbers(o.r()).c_str(), numbers(o.x()).c_str());
    }
    std::fflush(stdout);
  });
  auto next_look = std::chrono::steady_clock::now();
  while (!interrupted && (count == 0 || printed < count)) {
    reader->wait(kPollPeriod);
    reader->take(Channel::kOutput, sink);
    io.poll();
    if (std::chrono::steady_clock::now() < next_look) continue;
    next_look = std::chrono::steady_clock::now() + std::chrono::seconds(1);
    const std::vector<Announcement> now = find();
    if (now.empty() || now.front().state == "done") break;  // gone, or sends no more
  }
  reader->take(Channel::kOutput, sink);
  return 0;
}

}  // namespace tasksync
