#pragma once
// Options shared by `tasksync agent`, `tasksync coordinator` and `tasksync run`.

#include <chrono>
#include <string>
#include <vector>

#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {

enum class Clock {
  kVirtual,   ///< deterministic: step k waits for the neighbour samples the link model says arrived
  kRealtime,  ///< 1 kHz wall-clock loop with absolute deadlines
};

/// "virtual" / "realtime".
const char* to_string(Clock clock);

struct ProcessOptions {
  std::string scenario_file;
  std::vector<std::string> overrides;  ///< --set key=value
  std::string run_id = "default";      ///< topic prefix shared by one run's processes
  Clock clock = Clock::kVirtual;
  std::uint32_t domain = 0;
  /// Cyclone XML file, or the name of a config of deploy/cyclonedds (compiled in: loopback,
  /// lan-multicast, lan-unicast, ...); empty: TASKSYNC_DDS_CONFIG (same forms), else
  /// CYCLONEDDS_URI, else loopback.
  std::string dds_config;
  /// How long to wait for discovery, START, or a neighbour's sample before giving up
  /// (default_timeout unless given).
  std::chrono::seconds timeout{60};
  /// Coordinator: serve /status and /metrics on 127.0.0.1 at this port (0: any free one, printed);
  /// -1: no status endpoint.
  int status_port = -1;
  /// Coordinator: the launcher that started it made sure no run with this run id is live, so it
  /// does not listen for one again (refuse_live_run_id).
  bool run_id_checked = false;
};

/// The DDS participant lease of every tasksync process [s] (docs/reliability.md): shorter than
/// DDS's 10 s, so a dead process is forgotten sooner, and longer than the partitions a run should
/// ride out (a participant forgotten during a cut is found again only by discovery, which took
/// 1.9 s after a 3 s cut with a 2 s lease).
inline constexpr double kParticipantLease = 5.0;

/// The participant lease of a run's agents and coordinator [s]: kParticipantLease, or 0.25 s per
/// process when that is longer (from 20 agents on). Every participant renews its lease to every
/// other (SPDP and the participant message writer, reliable), so the domain's renewal traffic
/// grows as N^2 / lease: a lease growing with N keeps each process's share as at N = 20. At
/// N = 128 the 5 s lease turned discovery into a collapse (1 000 000 UDP datagrams dropped on
/// loopback, START after 330 s; 26 000 and 142 s at 30 s): docs/transport.md.
double participant_lease(std::size_t agents);

/// Transport options for a process with these roles.
transport::DdsOptions dds_options(const ProcessOptions& options, std::array<bool, transport::kChannelCount> write,
                                  std::array<bool, transport::kChannelCount> read);

/// --timeout's default for a run of `agents` agents: 60 s, or 3 s per agent when more. Discovery
/// on one host grows as N^2: 128 agents took 130-160 s to START on 2 cores (docs/transport.md).
std::chrono::seconds default_timeout(std::size_t agents);

/// Refuses (ConfigError, exit 2) a Cyclone config, the one `options` select, that cannot give each
/// of `processes` processes on one host a participant index: ParticipantIndex auto needs
/// MaxAutoParticipantIndex >= processes (Cyclone's indices lie below it); a fixed index serves one.
/// "none" has no limit.
void check_participant_indices(const ProcessOptions& options, int processes);

/// Nanoseconds on CLOCK_REALTIME (cross-host stamps, the transport's arrival stamps) and
/// CLOCK_MONOTONIC (deadlines).
using transport::realtime_ns;
std::int64_t monotonic_ns();

}  // namespace tasksync
