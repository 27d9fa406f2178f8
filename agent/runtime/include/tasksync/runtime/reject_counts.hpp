#pragma once
// Why a received message was dropped before use, counted per reason, and the limit on how often
// such drops are logged (docs/reliability.md, "Wire input validation"). The checks themselves
// live in the wire layer (tasksync/distributed/input_validator.hpp); the counts travel in the
// agents' reports into summary.json. The run protocol's reasons (ControlReject) are the wire
// layer's; an output sample's are here, since a link's statistics (LinkResult) count them.

#include <array>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>

namespace tasksync {

/// Why an agent output sample (AgentOutputMsg) was dropped, in the order the checks run.
enum class SampleReject {
  kUnknownSender,   ///< the envelope key is no agent of the scenario
  kNotNeighbour,    ///< an agent, but with no link to this one
  kOversized,       ///< more bytes than the size cap: not parsed
  kMalformed,       ///< does not parse as AgentOutputMsg
  kSenderMismatch,  ///< the payload names another sender than the envelope key
  kWrongDimension,  ///< r or X does not have the task dimension m, or the reference m + 2 (docs/operator.md)
  kNonFinite,       ///< NaN or Inf in the send time, r, X or the reference
  kOutOfBound,      ///< a component of r, X or the reference's o beyond wire.max_abs_value; its h outside [0, 1] or tau after the send time
  kBadWallStamp,    ///< wall_send_ns is not a positive CLOCK_REALTIME stamp
  kStepOutOfRange,  ///< step past the run's end, or further ahead than a neighbour can lead
  kStaleStep,       ///< step not after the link's last accepted one (replay, duplicate, reorder)
  kStaleSendTime,   ///< send time not after the link's last accepted one
  kTimeMismatch,    ///< send time is not step * dt
  kCount
};

/// The reason's name in summary.json and in logs, e.g. "stale_step".
const char* to_string(SampleReject reason);
/// What the reason means, in a few words, for logs.
const char* describe(SampleReject reason);

/// Drops per reason.
template <typename Reason>
class RejectCounts {
 public:
  static constexpr std::size_t kReasons = static_cast<std::size_t>(Reason::kCount);

  void add(Reason reason, long n = 1) { counts_[index(reason)] += n; }
  long operator[](Reason reason) const { return counts_[index(reason)]; }
  long total() const {
    long sum = 0;
    for (long n : counts_) sum += n;
    return sum;
  }
  /// {name: count} for every reason.
  nlohmann::json to_json() const {
    nlohmann::json out = nlohmann::json::object();
    for (std::size_t i = 0; i < kReasons; ++i) out[to_string(static_cast<Reason>(i))] = counts_[i];
    return out;
  }
  /// Adds the counts of a {name: count} map (a report from another process); unknown names are
  /// ignored, so a newer sender's reasons do not break an older reader.
  template <typename Map>
  void add_named(const Map& named) {
    for (std::size_t i = 0; i < kReasons; ++i) {
      const auto it = named.find(std::string(to_string(static_cast<Reason>(i))));
      if (it != named.end()) counts_[i] += static_cast<long>(it->second);
    }
  }

 private:
  static std::size_t index(Reason reason) { return static_cast<std::size_t>(reason); }
  std::array<long, kReasons> counts_{};
};

/// Which drops to log, so that a flood of bad input cannot flood the log: the first of each
/// reason, then at most one per reason per `interval`.
template <typename Reason>
class RejectLog {
 public:
  /// @param interval least time between two logged drops of one reason [s]
  explicit RejectLog(double interval = 1.0) : interval_(interval) {}

  /// Notes one drop at monotonic time `now` [s].
  /// @return -1 when this drop is not to be logged; else how many drops of this reason went
  ///         unlogged since the last logged one.
  long admit(Reason reason, double now) {
    Entry& e = entries_[static_cast<std::size_t>(reason)];
    if (e.logged && now - e.last < interval_) {
      ++e.unlogged;
      return -1;
    }
    const long unlogged = e.unlogged;
    e = {true, now, 0};
    return unlogged;
  }

 private:
  struct Entry {
    bool logged = false;
    double last = 0.0;  ///< when the last logged one came [s]
    long unlogged = 0;
  };
  double interval_;
  std::array<Entry, RejectCounts<Reason>::kReasons> entries_{};
};

}  // namespace tasksync
