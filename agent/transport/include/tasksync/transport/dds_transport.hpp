#pragma once
// Transport over Cyclone DDS (C API). This header is the only one in the project that the DDS
// implementation stands behind; nothing outside dds_transport.cpp includes <dds/dds.h>.

#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "tasksync/transport/transport.hpp"

namespace tasksync::transport {

/// DDS Security files of one identity (docs/security.md), as paths: Cyclone's authentication,
/// access-control and cryptography plugins are configured with them on the participant.
struct DdsSecurity {
  std::string identity_ca;           ///< signs every participant's certificate
  std::string identity_certificate;  ///< this process's certificate (its subject is its name)
  std::string private_key;           ///< this process's key
  std::string permissions_ca;        ///< signs the two documents below
  std::string governance;            ///< S/MIME-signed governance document
  std::string permissions;           ///< S/MIME-signed permissions document
};

/// DDS Security refused this process's identity or one of its endpoints: the material does not
/// allow what the process asked for (the message says what, in Cyclone's words).
class SecurityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct DdsOptions {
  std::string run_id;        ///< topic prefix: concurrent runs and parallel tests never cross
  std::uint32_t domain = 0;  ///< DDS domain id
  /// Cyclone XML configuration; empty: CYCLONEDDS_URI if set, else the built-in loopback config.
  std::string config;
  /// Output topic QoS: best-effort keep-last (real-time clock) or reliable keep-all (virtual).
  bool realtime_outputs = false;
  /// Hold writes until flush() and pack them into fewer packets (Cyclone's WriteBatch, which is
  /// process-wide): for the virtual clock, where throughput matters and latency does not.
  bool batch_writes = false;
  std::array<bool, kChannelCount> write{};  ///< channels this process publishes on
  std::array<bool, kChannelCount> read{};   ///< channels this process subscribes to
  /// Outputs travel on one topic per sender (`..._output_<id>`), so a receiver gets its
  /// neighbours' samples only: the id this process publishes outputs as, and the senders it
  /// subscribes to.
  std::uint32_t output_sender = 0;
  std::vector<std::uint32_t> output_subscriptions;
  /// Failure detection on the output topics (docs/reliability.md), in seconds; 0: DDS's default
  /// (none). The deadline is offered by writers and requested by readers alike.
  double output_deadline = 0.0;
  double output_liveliness_lease = 0.0;  ///< AUTOMATIC liveliness lease
  /// How long others keep this process's participant after its last sign of life [s]; 0: DDS's
  /// default (10 s). Until then a reliable writer keeps data for a dead reader.
  double participant_lease = 0.0;
  /// How long publishing on the telemetry channel may wait for room [s]: 0 for a process whose
  /// loop must never stall on a slow or dead coordinator (it then drops and counts).
  double telemetry_blocking = 30.0;
  /// Authentication, access control and encryption with these files; none: plain DDS. One
  /// secured identity per process: Cyclone's access control keeps the first one per domain.
  std::optional<DdsSecurity> security;
  /// With an output writer: mirror each output for ROS 2 (publish_ros2_output, docs/ros2.md) on
  /// `rt/tasksync/agent_<output_sender>/output`, type tasksync_msgs::msg::dds_::AgentOutput_.
  bool ros2_mirror = false;
  /// The participant's USER_DATA QoS, which discovery carries to every participant of the domain:
  /// how a process announces who it is (`tasksync ps`, docs/transport.md). Empty: none.
  std::string user_data;
};

/// Depth of the real-time output readers' keep-last history [samples].
inline constexpr int kRealtimeOutputDepth = 64;

/// The loopback configuration shipped as deploy/cyclonedds/loopback.xml.
const char* loopback_config();
/// The configuration shipped as deploy/cyclonedds/<name>.xml (`name` with or without .xml:
/// `loopback`, `lan-multicast`, `lan-unicast`, ...), or nullptr.
const char* shipped_config(std::string name);
/// The shipped configurations' names, comma-separated.
std::string shipped_config_names();

/// The QoS an endpoint actually carries, read back from DDS (docs/transport.md lists the choices).
struct QosSummary {
  bool reliable = false;
  bool keep_all = false;
  int depth = 0;  ///< keep-last depth
  bool transient_local = false;
};

class DdsTransport final : public Transport {
 public:
  /// @throws std::runtime_error naming the DDS call and its return code; SecurityError when DDS
  /// Security refuses the participant or an endpoint.
  explicit DdsTransport(const DdsOptions& options);
  /// Says on stderr which DDS call failed, if one does: it cannot throw.
  ~DdsTransport() override;

  /// The most one take() hands over from one reader. What arrives beyond it waits for the next
  /// take(): writers that publish faster than the sink consumes (128 agents' telemetry into the
  /// coordinator under the virtual clock) would otherwise keep take() from ever returning, and
  /// with it the caller's loop (the coordinator serves its live view between takes).
  static constexpr int kMaxTakePerReader = 1024;

  bool publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) override;
  void flush() override;
  int take(Channel channel, Sink& sink) override;
  void wait(std::chrono::milliseconds timeout) override;
  int matched_readers(Channel channel) const override;
  int matched_writers(Channel channel) const override;
  SenderStatus sender_status(std::size_t subscription) override;
  /// QoS of this process's writer (or reader) on `channel`; @throws if it has none.
  QosSummary qos(Channel channel, bool reader) const;
  /// Replaces the participant's USER_DATA; discovery announces the change at once. Sends a
  /// discovery message: for phase changes, never for the per-step path.
  void set_user_data(const std::string& text);
  /// One output on the ROS 2 mirror (DdsOptions::ros2_mirror), as rmw_cyclonedds presents a
  /// tasksync_msgs/msg/AgentOutput: reliable, keep-last 10, volatile (ROS 2's default profile),
  /// so a slow or absent ROS 2 reader never holds the agent up. Allocates nothing of its own (the
  /// sample borrows r and x); Cyclone's write path is as publish()'s.
  /// @param stamp_ns CLOCK_REALTIME [ns]
  void publish_ros2_output(std::int64_t stamp_ns, std::int64_t step, std::span<const double> r,
                           std::span<const double> x);
  /// The USER_DATA of every other participant this one's discovery knows alive on the domain
  /// (DDS's built-in DCPSParticipant topic), in no particular order; empty strings included.
  std::vector<std::string> peers_user_data();

 private:
  struct Entities;
  std::unique_ptr<Entities> e_;
};

}  // namespace tasksync::transport
