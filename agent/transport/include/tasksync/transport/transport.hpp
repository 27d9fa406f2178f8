#pragma once
// The transport boundary: keyed byte messages on four channels. The agent runtime and the
// coordinator see only this interface; DDS lives behind it (dds_transport.hpp), and an in-memory
// bus serves unit tests (memory_transport.hpp).

#include <time.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>

namespace tasksync::transport {

enum class Channel {
  kOutput = 0,     ///< OutputBatchMsg, keyed by sender: r_i every step
  kTelemetry = 1,  ///< TelemetryMsg, keyed by agent: to the coordinator
  kControl = 2,    ///< RunControlMsg from the coordinator: START / STOP / CLOCK_PROBE / OPERATOR
  /// RunControlMsg from the agents: READY / RUNNING / CLOCK_REPLY, read by the coordinator only.
  /// Apart from kControl so that no agent reads (nor is matched with) any other agent's: one
  /// shared topic made N^2 reliable writer-reader pairs (docs/transport.md).
  kStatus = 3,
};
inline constexpr int kChannelCount = 4;

/// What the middleware counted of one subscribed output sender so far; at the end of a run, the
/// `dds_*` keys of its link in summary.json (docs/reliability.md).
struct SenderCounters {
  long deadline_missed = 0;   ///< requested-deadline-missed events
  long liveliness_lost = 0;   ///< alive -> not-alive transitions
  /// Samples that arrived and were pushed out of the transport's arrival queue, oldest first,
  /// before a take() handed them over (real-time outputs over DDS: kRealtimeOutputDepth per sender).
  long arrivals_overflowed = 0;
};

/// What the middleware says of one subscribed output sender (docs/reliability.md).
struct SenderStatus {
  bool alive = true;  ///< a matched writer of the sender asserts its liveliness
  SenderCounters counters;
};

/// Nanoseconds on CLOCK_REALTIME: the clock of arrival stamps, and of the senders' publish stamps
/// they are compared with.
inline std::int64_t realtime_ns() {
  timespec ts;
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

/// Receives the messages of one take() call.
class Sink {
 public:
  virtual ~Sink() = default;
  /// @param arrival_ns when this process received the message [CLOCK_REALTIME ns]: the moment it
  ///        arrived where the transport stamps arrivals (real-time outputs over DDS: a listener;
  ///        the in-memory bus: publish), else when take() took it from the middleware.
  virtual void on_message(std::uint32_t key, std::span<const std::uint8_t> bytes, std::int64_t arrival_ns) = 0;
};

class Transport {
 public:
  virtual ~Transport() = default;
  /// Sends one message. On kTelemetry and kOutput: false when a reliable channel had no room
  /// for it within its blocking time (it is dropped; the caller counts it). On kControl and kStatus
  /// that is an error instead: a lost READY, START or STOP must stop the process, not go unnoticed.
  /// @throws std::runtime_error when the transport fails, or a control message could not be sent.
  virtual bool publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) = 0;
  /// Sends what publish() may have held back (write batching); a no-op when nothing is held.
  virtual void flush() = 0;
  /// Hands the messages received on `channel` since the last call to `sink`, each with its
  /// arrival stamp, in order per sender; returns the count. Never waits for a lock the receiving
  /// side holds: what arrives while take() runs may be handed over by the next take(), and a
  /// transport may bound what one call hands over (the rest follows in the next calls). Does not
  /// allocate on a real-time output channel once warm. An exception from `sink` passes through:
  /// the message it threw on counts as taken, and the messages after it are handed over by the
  /// next take(), in order.
  virtual int take(Channel channel, Sink& sink) = 0;
  /// Blocks until a message may be waiting on a read channel, or until `timeout`.
  virtual void wait(std::chrono::milliseconds timeout) = 0;
  /// Remote endpoints matched on `channel`: readers of what this process writes, or writers of
  /// what it reads.
  virtual int matched_readers(Channel channel) const = 0;
  virtual int matched_writers(Channel channel) const = 0;
  /// The middleware's view of the sender of the `subscription`-th output subscription; always
  /// alive where there is no middleware (in memory).
  virtual SenderStatus sender_status(std::size_t subscription) = 0;
};

}  // namespace tasksync::transport
