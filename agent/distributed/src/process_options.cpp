#include "tasksync/distributed/process_options.hpp"

#include <time.h>

#include <fstream>
#include <sstream>

#include "tasksync/runtime/config_node.hpp"

namespace tasksync {

const char* to_string(Clock clock) { return clock == Clock::kVirtual ? "virtual" : "realtime"; }

transport::DdsOptions dds_options(const ProcessOptions& o, std::array<bool, transport::kChannelCount> write,
                                  std::array<bool, transport::kChannelCount> read) {
  transport::DdsOptions d;
  d.run_id = o.run_id;
  d.domain = o.domain;
  if (!o.dds_config.empty()) {
    std::ifstream file(o.dds_config);
    if (!file) throw ConfigError("--dds-config " + o.dds_config + ": cannot read the file");
    std::stringstream text;
    text << file.rdbuf();
    d.config = text.str();
  }
  d.realtime_outputs = o.clock == Clock::kRealtime;
  d.batch_writes = o.clock == Clock::kVirtual;
  d.write = write;
  d.read = read;
  return d;
}

static std::int64_t now_ns(clockid_t clock) {
  timespec ts;
  clock_gettime(clock, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
std::int64_t realtime_ns() { return now_ns(CLOCK_REALTIME); }
std::int64_t monotonic_ns() { return now_ns(CLOCK_MONOTONIC); }

}  // namespace tasksync
