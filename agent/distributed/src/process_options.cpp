#include "tasksync/distributed/process_options.hpp"

#include <algorithm>

#include <time.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tasksync/scenario/config_node.hpp"

namespace tasksync {

const char* to_string(Clock clock) { return clock == Clock::kVirtual ? "virtual" : "realtime"; }

namespace {

/// An XML text without its <!-- comments -->.
std::string without_comments(std::string text) {
  for (std::size_t open; (open = text.find("<!--")) != std::string::npos;) {
    const std::size_t close = text.find("-->", open);
    text.erase(open, close == std::string::npos ? std::string::npos : close + 3 - open);
  }
  return text;
}

/// Cyclone expands ${NAME} in a config's values and an unset NAME becomes "", which fails later
/// and obscurely ("interface  not found") or not at all (no peer): name it here instead. The
/// ${NAME:-default} forms are left to Cyclone; comments are not expanded.
void check_variables_set(const std::string& config, const std::string& source) {
  const std::string text = without_comments(config);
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

/// A Cyclone config's text and where it came from, for messages.
struct ConfigText {
  std::string source;
  std::string text;
};

/// The Cyclone config named by --dds-config, else by TASKSYNC_DDS_CONFIG: a shipped name
/// (deploy/cyclonedds/<name>[.xml], compiled in) or a file. Empty when neither is given.
ConfigText config_text(const std::string& option) {
  const char* env = std::getenv("TASKSYNC_DDS_CONFIG");
  const std::string name = !option.empty() ? option : env ? env : "";
  if (name.empty()) return {};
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
  return {source, text};
}

/// The config a process of these options runs with, as DdsTransport picks it: --dds-config or
/// TASKSYNC_DDS_CONFIG, else CYCLONEDDS_URI (inline XML or one file), else the built-in loopback
/// config. Empty text when CYCLONEDDS_URI names something this cannot read (a list of files).
ConfigText effective_config(const ProcessOptions& o) {
  if (ConfigText named = config_text(o.dds_config); !named.text.empty()) return named;
  const char* env = std::getenv("CYCLONEDDS_URI");
  if (!env || !*env) return {"the built-in loopback config (deploy/cyclonedds/loopback.xml)", transport::loopback_config()};
  std::string uri = env;
  const std::string source = "CYCLONEDDS_URI=" + uri;
  if (uri.find('<') != std::string::npos) return {source, uri};
  if (uri.starts_with("file://")) uri.erase(0, 7);
  std::ifstream file(uri);
  if (!file || uri.find(',') != std::string::npos) return {source, ""};
  std::stringstream content;
  content << file.rdbuf();
  return {source, content.str()};
}

/// The text of the first <tag>...</tag> outside comments, trimmed; empty if none.
std::string element_text(const std::string& config, const std::string& tag) {
  const std::string text = without_comments(config);
  const std::size_t begin = text.find("<" + tag + ">");
  if (begin == std::string::npos) return "";
  const std::size_t from = begin + tag.size() + 2;
  const std::size_t end = text.find("</", from);
  std::string value = text.substr(from, end - from);
  value.erase(0, value.find_first_not_of(" \t\n"));
  value.erase(value.find_last_not_of(" \t\n") + 1);
  return value;
}

}  // namespace

transport::DdsOptions dds_options(const ProcessOptions& o, std::array<bool, transport::kChannelCount> write,
                                  std::array<bool, transport::kChannelCount> read) {
  transport::DdsOptions d;
  d.run_id = o.run_id;
  d.domain = o.domain;
  d.config = config_text(o.dds_config).text;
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

double participant_lease(std::size_t agents) {
  return std::max(kParticipantLease, 0.25 * static_cast<double>(agents + 1));
}

void check_participant_indices(const ProcessOptions& o, int processes) {
  const ConfigText config = effective_config(o);
  // Cyclone's default: "none" (arbitrary ports, no limit, but no unicast discovery either).
  const std::string index = element_text(config.text, "ParticipantIndex");
  if (config.text.empty() || index.empty() || index == "none" || index == "default") return;
  const std::string expected = "; " + std::to_string(processes) + " tasksync processes share this host (" +
                               std::to_string(processes - 1) + " agents and the coordinator): docs/transport.md";
  if (index != "auto") {
    throw ConfigError(config.source + ": Discovery/ParticipantIndex " + index +
                      " gives every process of the host the same index; expected auto" + expected);
  }
  const std::string max_text = element_text(config.text, "MaxAutoParticipantIndex");
  int max_index = 9;  // Cyclone's default
  if (!max_text.empty()) {
    try {
      max_index = std::stoi(max_text);
    } catch (const std::exception&) {
      return;  // a value Cyclone itself will judge, e.g. ${VARIABLE}
    }
  }
  // Cyclone hands out indices below the maximum: 9 (its default) serves 9 processes, measured.
  if (processes > max_index) {
    throw ConfigError(config.source + ": Discovery/MaxAutoParticipantIndex " + std::to_string(max_index) +
                      " serves " + std::to_string(max_index) + " processes per host; expected at least " +
                      std::to_string(processes) + expected);
  }
}

static std::int64_t now_ns(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
std::chrono::seconds default_timeout(std::size_t agents) {
  return std::chrono::seconds(std::max<std::size_t>(60, 3 * agents));
}

std::int64_t monotonic_ns() { return now_ns(CLOCK_MONOTONIC); }

}  // namespace tasksync
