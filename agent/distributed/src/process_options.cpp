#include "tasksync/distributed/process_options.hpp"

#include <time.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tasksync/runtime/config_node.hpp"

namespace tasksync {

const char* to_string(Clock clock) { return clock == Clock::kVirtual ? "virtual" : "realtime"; }

namespace {

/// Cyclone expands ${NAME} in a config's values and an unset NAME becomes "", which fails later
/// and obscurely ("interface  not found") or not at all (no peer): name it here instead. The
/// ${NAME:-default} forms are left to Cyclone; comments are not expanded.
void check_variables_set(const std::string& config, const std::string& source) {
  std::string text = config;
  for (std::size_t open; (open = text.find("<!--")) != std::string::npos;) {
    const std::size_t close = text.find("-->", open);
    text.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  for (std::size_t at = text.find("${"); at != std::string::npos; at = text.find("${", at + 2)) {
    const std::size_t end = text.find_first_not_of(
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_", at + 2);
    if (end == std::string::npos || text[end] != '}') continue;
    const std::string name = text.substr(at + 2, end - at - 2);
    const char* value = std::getenv(name.c_str());
    if (!value || !*value) {
      throw ConfigError(source + ": the config uses ${" + name + "}, which is not set (docs/deploy.md)");
    }
  }
}

/// The Cyclone config text named by --dds-config, else by TASKSYNC_DDS_CONFIG: a shipped name
/// (deploy/cyclonedds/<name>[.xml], compiled in) or a file. Empty when neither is given.
std::string config_text(const std::string& option) {
  const char* env = std::getenv("TASKSYNC_DDS_CONFIG");
  const std::string name = !option.empty() ? option : env ? env : "";
  if (name.empty()) return "";
  const std::string source = (!option.empty() ? "--dds-config " : "TASKSYNC_DDS_CONFIG=") + name;
  std::string text;
  if (const char* shipped = transport::shipped_config(name)) {
    text = shipped;
  } else {
    std::ifstream file(name);
    if (!file) {
      throw ConfigError(source + ": cannot read the file (or name a shipped config: " +
                        transport::shipped_config_names() + ")");
    }
    std::stringstream content;
    content << file.rdbuf();
    text = content.str();
  }
  check_variables_set(text, source);
  return text;
}

}  // namespace

transport::DdsOptions dds_options(const ProcessOptions& o, std::array<bool, transport::kChannelCount> write,
                                  std::array<bool, transport::kChannelCount> read) {
  transport::DdsOptions d;
  d.run_id = o.run_id;
  d.domain = o.domain;
  d.config = config_text(o.dds_config);
  d.realtime_outputs = o.clock == Clock::kRealtime;
  d.batch_writes = o.clock == Clock::kVirtual;
  // A process that dies is forgotten within kParticipantLease, not DDS's 10 s: until then
  // reliable writers hold data for its readers (docs/reliability.md).
  d.participant_lease = kParticipantLease;
  // A real-time agent's loop must never wait on the coordinator.
  if (o.clock == Clock::kRealtime) d.telemetry_blocking = 0.0;
  d.write = write;
  d.read = read;
  return d;
}

static std::int64_t now_ns(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
std::int64_t monotonic_ns() { return now_ns(CLOCK_MONOTONIC); }

}  // namespace tasksync
