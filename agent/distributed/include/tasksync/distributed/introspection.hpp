#pragma once
// Who is on the domain, and what one agent sends: `tasksync ps` and `tasksync echo`
// (docs/transport.md#introspection-ps-and-echo). Every agent and coordinator announces itself in
// its DDS participant's USER_DATA (an Announcement, updated at each phase change, never per step);
// `ps` reads those from DDS's built-in participant topic, and the newest step of each running
// agent from its output topic, as `echo` reads that topic.

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tasksync/distributed/process_options.hpp"

namespace tasksync {

/// What a tasksync process says of itself in its participant's USER_DATA.
struct Announcement {
  std::string role;  ///< "agent" or "coordinator"
  int id = 0;        ///< the agent's id in the scenario; 0 for the coordinator
  std::string host;
  long pid = 0;
  std::string run_id;
  /// agent: starting, ready (READY sent), running, done (report sent); coordinator: waiting,
  /// running (START sent, or resumed), done (summary written).
  std::string state;
};

/// Called at each phase change with the new state: the process puts it into its USER_DATA.
using Announce = std::function<void(const char* state)>;

/// This process's announcement (host name and pid filled in).
Announcement announcement(const std::string& role, int id, const std::string& run_id, const std::string& state);
/// USER_DATA text: one JSON object, {"tasksync": {...}}.
std::string encode_announcement(const Announcement& a);
/// nullopt for USER_DATA that is not a tasksync announcement (other DDS applications, `ps` itself).
std::optional<Announcement> decode_announcement(std::string_view user_data);

/// How long a new coordinator or launcher listens for a run already live with its run id: on
/// loopback a running coordinator is heard within 5 ms (SPDP is answered at once), so 50 times
/// that; a LAN adds its round trips.
inline constexpr std::chrono::milliseconds kLiveRunWindow{250};

/// The coordinator of a live run (waiting or running) with this run id, heard on `net`'s domain
/// within `window`; nullopt if there is none. One on this host whose process is gone (killed, its
/// participant not yet expired) is not live: a coordinator restarted mid-run takes over its run.
std::optional<Announcement> live_coordinator(transport::DdsTransport& net, const std::string& run_id,
                                             std::chrono::milliseconds window = kLiveRunWindow);
/// @throws ConfigError (exit 2) naming the run id, and who has it, when live_coordinator finds one.
/// Agents with the run id are no conflict: agents started by hand wait for their coordinator.
void refuse_live_run_id(transport::DdsTransport& net, const ProcessOptions& options);
/// The same, from a participant of its own that only listens (the launcher, before any process).
void refuse_live_run_id(const ProcessOptions& options);

struct IntrospectionOptions {
  ProcessOptions process;  ///< domain, DDS config
  std::string run_id;      ///< only this run; empty: every run on the domain
  bool json = false;
  /// ps: how long to listen for participants and samples; echo: how long to wait for the agent.
  std::chrono::milliseconds wait{2000};
};

/// `tasksync ps`: one line per live agent and coordinator (role, id, run id, state, step, host,
/// pid), sorted by run id, role, id; or one JSON array. Returns the exit status: 0, even when
/// nothing is found.
int run_ps(const IntrospectionOptions& options);

/// `tasksync echo AGENT`: that agent's r_i samples, decoded, as they arrive: text, or one JSON
/// object per line. Ends after `count` samples (0: never), on SIGINT / SIGTERM, or when the agent
/// is gone. Exit 1 when the agent is not found within options.wait, 2 when several runs have it
/// and no run id was given.
int run_echo(const IntrospectionOptions& options, int agent, long count);

}  // namespace tasksync
