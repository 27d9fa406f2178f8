#include "tasksync/transport/dds_transport.hpp"

#include <dds/dds.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <utility>

#include "envelope.h"
#include "tasksync_msgs/msg/dds_/AgentOutput_.h"
#include "loopback_config.hpp"
#include "tasksync/log/log.hpp"

namespace tasksync::transport {
namespace {

std::string failure(dds_return_t rc, const char* what) {
  return std::string("DDS ") + what + " failed: " + dds_strretcode(rc) + " (" + std::to_string(rc) + ")";
}

/// Every Cyclone return code passes through here or, where nothing may throw, through report()
/// (STYLE 5). Returns `rc` (an entity or a count) when it is not an error.
dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc >= 0) return rc;
  if (rc == DDS_RETCODE_NOT_ALLOWED_BY_SECURITY) throw SecurityError(failure(rc, what));  // access control said no
  throw std::runtime_error(failure(rc, what));
}

/// For destructors and for cleaning up while another error is on its way: a failure is said on
/// stderr, and what follows goes on.
void report(dds_return_t rc, const char* what) noexcept {
  if (rc < 0) log::error(failure(rc, what));
}

using Qos = std::unique_ptr<dds_qos_t, decltype(&dds_delete_qos)>;
Qos make_qos() { return {dds_create_qos(), &dds_delete_qos}; }
/// A reader copies its listener at creation.
using Listener = std::unique_ptr<dds_listener_t, decltype(&dds_delete_listener)>;

/// One batch of samples that dds_take loaned from Cyclone, given back on every way out of the
/// scope, so that a sink's exception cannot keep Cyclone's buffers.
class Loan {
 public:
  static constexpr int kBatch = 64;
  explicit Loan(dds_entity_t reader) : reader_(reader) {
    size_ = check(dds_take(reader_, samples_, infos_, kBatch, kBatch), "take");
  }
  ~Loan() {
    if (size_ > 0) report(dds_return_loan(reader_, samples_, size_), "return_loan");
  }
  Loan(const Loan&) = delete;
  Loan& operator=(const Loan&) = delete;

  int size() const { return size_; }
  /// The i-th sample, or nullptr where DDS says only that an instance changed state.
  const tasksync_Envelope* operator[](int i) const {
    return infos_[i].valid_data ? static_cast<const tasksync_Envelope*>(samples_[i]) : nullptr;
  }
  /// Gives the samples back now, where a failure can throw.
  void give_back() {
    if (const int n = std::exchange(size_, 0); n > 0) check(dds_return_loan(reader_, samples_, n), "return_loan");
  }

 private:
  dds_entity_t reader_;
  void* samples_[kBatch] = {nullptr};  // a null first entry asks Cyclone for a loan
  dds_sample_info_t infos_[kBatch];
  int size_ = 0;
};

/// The real-time outputs of one sender, taken from DDS by the reader's listener the moment they
/// arrive and stamped then: a sample's latency is its transit, not also the wait for the
/// receiver's next take (docs/transport.md). The listener fills one ring of
/// kRealtimeOutputDepth slots; take() swaps it for its own emptied one under a lock held for the
/// swap alone, which it only tries (a 1 kHz loop never waits on Cyclone's thread), and hands the
/// messages over without the lock. Where the ring is full the oldest gives way, as in the
/// keep-last reader history the listener empties, and is counted.
class ArrivalQueue {
 public:
  /// @param wake set when a message is filed, so that DdsTransport::wait() returns
  void set_wake(dds_entity_t wake) { wake_ = wake; }

  /// Cyclone's data-available listener of the sender's reader: calls for one reader never overlap
  /// (Cyclone serializes them). Runs on Cyclone's receive thread, so it throws nothing.
  static void on_data_available(dds_entity_t reader, void* self) noexcept {
    static_cast<ArrivalQueue*>(self)->file(reader);
  }

  /// Hands over what take() had left after a sink's exception, then everything filed since.
  int hand_over(Sink& sink) {
    int count = drain(sink);
    if (mutex_.try_lock()) {  // else the listener is filing right now: the next take() gets it all
      std::swap(filling_, handing_);
      mutex_.unlock();
      count += drain(sink);
    }
    return count;
  }
  long overflowed() const { return overflowed_.load(std::memory_order_relaxed); }

 private:
  struct Arrival {
    std::uint32_t key = 0;
    std::int64_t arrival_ns = 0;
    std::vector<std::uint8_t> bytes;  ///< keeps its capacity: a warm slot does not allocate
  };
  struct Ring {
    std::array<Arrival, kRealtimeOutputDepth> slots;
    int first = 0, size = 0;
  };

  void file(dds_entity_t reader) noexcept {
    const std::int64_t arrival_ns = realtime_ns();  // first: what follows is not transit
    try {
      for (bool full = true; full;) {
        Loan loan(reader);
        full = loan.size() == Loan::kBatch;
        const std::lock_guard<std::mutex> lock(mutex_);
        for (int i = 0; i < loan.size(); ++i) {
          if (const tasksync_Envelope* m = loan[i]) push(*m, arrival_ns);
        }
      }
      report(dds_set_guardcondition(wake_, true), "set_guardcondition");
    } catch (const std::exception& e) {
      log::error(std::string("output listener: ") + e.what());
    }
  }

  /// Under mutex_.
  void push(const tasksync_Envelope& m, std::int64_t arrival_ns) {
    Ring& ring = *filling_;
    if (ring.size == kRealtimeOutputDepth) {
      ring.first = (ring.first + 1) % kRealtimeOutputDepth;
      --ring.size;
      overflowed_.fetch_add(1, std::memory_order_relaxed);
    }
    Arrival& slot = ring.slots[(ring.first + ring.size) % kRealtimeOutputDepth];
    ++ring.size;
    slot.key = m.key;
    slot.arrival_ns = arrival_ns;
    slot.bytes.assign(m.payload._buffer, m.payload._buffer + m.payload._length);
  }

  /// The listener never touches handing_, so its slots stay valid while a sink reads them.
  int drain(Sink& sink) {
    Ring& ring = *handing_;
    int count = 0;
    while (ring.size > 0) {
      const Arrival& a = ring.slots[ring.first];
      ring.first = (ring.first + 1) % kRealtimeOutputDepth;  // first: the message a sink throws on counts as taken
      --ring.size;
      sink.on_message(a.key, a.bytes, a.arrival_ns);
      ++count;
    }
    return count;
  }

  std::mutex mutex_;
  std::array<Ring, 2> rings_;
  Ring* filling_ = &rings_[0];  ///< the listener's, under mutex_
  Ring* handing_ = &rings_[1];  ///< take()'s
  std::atomic<long> overflowed_{0};
  dds_entity_t wake_ = 0;
};

const char* channel_name(int c) {
  static const char* const names[kChannelCount] = {"output", "telemetry", "control", "status"};
  return names[c];
}

/// QoS per topic, documented in docs/transport.md.
Qos channel_qos(int c, const DdsOptions& o, bool reader) {
  Qos owned = make_qos();
  dds_qos_t* qos = owned.get();
  const bool output = c == static_cast<int>(Channel::kOutput);
  if (output && o.output_deadline > 0.0) dds_qset_deadline(qos, static_cast<dds_duration_t>(o.output_deadline * 1e9));
  if (output && o.output_liveliness_lease > 0.0) {
    dds_qset_liveliness(qos, DDS_LIVELINESS_AUTOMATIC, static_cast<dds_duration_t>(o.output_liveliness_lease * 1e9));
  }
  if (output && o.realtime_outputs) {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, reader ? kRealtimeOutputDepth : 1);
  } else if (c == static_cast<int>(Channel::kControl) || c == static_cast<int>(Channel::kStatus)) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);  // last message per key (agent)
  } else {
    // Virtual-clock outputs and all telemetry: nothing may be lost; a slow reader throttles,
    // except where telemetry must not stall its writer (then it is dropped and counted).
    const bool telemetry = c == static_cast<int>(Channel::kTelemetry);
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE,
                         telemetry && !reader ? static_cast<dds_duration_t>(o.telemetry_blocking * 1e9) : DDS_SECS(30));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  }
  return owned;
}

/// Participant QoS that loads Cyclone's security plugins (dds_security_auth, _ac, _crypto, from
/// libddsc0debian) with one identity's files: on the participant rather than in the XML, so
/// that whichever domain config is in use (loopback, LAN, CYCLONEDDS_URI) stays as it is.
Qos security_qos(const DdsSecurity& s) {
  Qos owned = make_qos();
  dds_qos_t* qos = owned.get();
  const auto prop = [qos](const std::string& name, const std::string& value) {
    dds_qset_prop(qos, name.c_str(), value.c_str());
  };
  // Each plugin: dds.sec.<kind>.library.{path, init, finalize}.
  const auto plugin = [&](const std::string& kind, const std::string& library, const std::string& entry) {
    prop("dds.sec." + kind + ".library.path", "dds_security_" + library);
    prop("dds.sec." + kind + ".library.init", "init_" + entry);
    prop("dds.sec." + kind + ".library.finalize", "finalize_" + entry);
  };
  const auto file = [](const std::string& path) { return "file:" + path; };
  plugin("auth", "auth", "authentication");
  prop("dds.sec.auth.identity_ca", file(s.identity_ca));
  prop("dds.sec.auth.identity_certificate", file(s.identity_certificate));
  prop("dds.sec.auth.private_key", file(s.private_key));
  plugin("access", "ac", "access_control");
  prop("dds.sec.access.permissions_ca", file(s.permissions_ca));
  prop("dds.sec.access.governance", file(s.governance));
  prop("dds.sec.access.permissions", file(s.permissions));
  plugin("crypto", "crypto", "crypto");
  return owned;
}

/// While alive, holds back the errors Cyclone logs (other messages still go to stderr): when DDS
/// Security refuses a participant, the call returns a bare error code and the log alone says
/// why, which then goes into the exception. The sink is process-wide; Cyclone's default
/// returns at destruction.
class SecurityLog {
 public:
  SecurityLog() { dds_set_log_sink(&SecurityLog::collect, this); }
  ~SecurityLog() { dds_set_log_sink(nullptr, nullptr); }
  SecurityLog(const SecurityLog&) = delete;
  SecurityLog& operator=(const SecurityLog&) = delete;
  std::string errors() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return errors_;
  }
  /// Prints the errors held back, for when they stopped nothing.
  void pass_on() {
    const std::string held = errors();
    if (!held.empty()) log::warn("DDS: " + held);
  }

 private:
  static void collect(void* self, const dds_log_data_t* data) {
    std::string message(data->message, data->size);
    while (!message.empty() && std::isspace(static_cast<unsigned char>(message.back()))) message.pop_back();
    // A secured peer announcing itself before this process's participant exists is turned away
    // until its next announcement: expected while a group starts, so not worth a warning.
    if (message.starts_with("Remote secure participant ") && message.ends_with(" not allowed")) return;
    if (!(data->priority & (DDS_LC_ERROR | DDS_LC_FATAL))) {
      log::info("DDS: " + message);
      return;
    }
    auto* log = static_cast<SecurityLog*>(self);
    const std::lock_guard<std::mutex> lock(log->mutex_);
    log->errors_ += (log->errors_.empty() ? "" : "; ") + message;
  }
  std::mutex mutex_;
  std::string errors_;
};

}  // namespace

const char* loopback_config() { return shipped_config("loopback"); }

const char* shipped_config(std::string name) {
  if (name.ends_with(".xml")) name.resize(name.size() - 4);
  for (const ShippedConfig& c : kShippedConfigs) {
    if (name == c.name) return c.text;
  }
  return nullptr;
}

std::string shipped_config_names() {
  std::string names;
  for (const ShippedConfig& c : kShippedConfigs) names += (names.empty() ? "" : ", ") + std::string(c.name);
  return names;
}

struct DdsTransport::Entities {
  dds_entity_t domain = 0;
  dds_entity_t participant = 0;
  dds_entity_t waitset = 0;
  std::array<dds_entity_t, kChannelCount> writers{};
  std::array<std::vector<dds_entity_t>, kChannelCount> readers;  ///< outputs: one per sender
  /// Taken but not handed over, because the sink threw on an earlier message of their batch.
  struct Message {
    std::uint32_t key;
    std::vector<std::uint8_t> bytes;
    std::int64_t taken_ns;
  };
  std::array<std::deque<Message>, kChannelCount> pending;
  std::vector<SenderStatus> senders;  ///< per output reader: the last status read
  /// Real-time outputs only: per output reader, what its listener took on arrival.
  std::vector<ArrivalQueue> arrivals;
  dds_entity_t arrived = 0;  ///< guard condition set by those listeners, on the waitset
  dds_entity_t participants = 0;  ///< reader of the built-in DCPSParticipant topic, once asked
  dds_entity_t ros2_writer = 0;   ///< the ROS 2 mirror of the outputs, if asked for
  std::uint32_t ros2_agent = 0;
};

DdsTransport::DdsTransport(const DdsOptions& o) : e_(std::make_unique<Entities>()) {
  std::optional<SecurityLog> security_log;
  if (o.security) security_log.emplace();
  const char* env = std::getenv("CYCLONEDDS_URI");
  const std::string config = !o.config.empty() ? o.config : (env && *env) ? std::string() : loopback_config();
  if (!config.empty()) {
    // An explicit configuration for this process's domain; if another transport of this process
    // created the domain already, it is shared.
    const dds_entity_t domain = dds_create_domain(o.domain, config.c_str());
    if (domain >= 0) e_->domain = domain;
    else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) check(domain, "create_domain");
  }
  dds_write_set_batch(o.batch_writes);
  std::string topic_in_setup;  ///< for a refusal's message
  try {
    const Qos participant_qos = o.security ? security_qos(*o.security) : make_qos();
    // Cyclone takes a participant's lease from its liveliness QoS.
    if (o.participant_lease > 0.0) {
      dds_qset_liveliness(participant_qos.get(), DDS_LIVELINESS_AUTOMATIC,
                          static_cast<dds_duration_t>(o.participant_lease * 1e9));
    }
    if (!o.user_data.empty()) dds_qset_userdata(participant_qos.get(), o.user_data.data(), o.user_data.size());
    e_->participant = check(dds_create_participant(o.domain, participant_qos.get(), nullptr), "create_participant");
    e_->waitset = check(dds_create_waitset(e_->participant), "create_waitset");
    // Real-time outputs are stamped on arrival (ArrivalQueue); the queues exist before their
    // listeners can run, and never move.
    const bool stamp_arrivals = o.realtime_outputs && o.read[static_cast<int>(Channel::kOutput)];
    if (stamp_arrivals) {
      e_->arrivals = std::vector<ArrivalQueue>(o.output_subscriptions.size());
      e_->arrived = check(dds_create_guardcondition(e_->participant), "create_guardcondition");
      check(dds_waitset_attach(e_->waitset, e_->arrived, static_cast<int>(Channel::kOutput)), "waitset_attach");
    }
    const std::string prefix = "tasksync_" + o.run_id + "_";
    auto topic_named = [&](const std::string& name) {
      topic_in_setup = prefix + name;
      return check(dds_create_topic(e_->participant, &tasksync_Envelope_desc, (prefix + name).c_str(), nullptr, nullptr),
                   "create_topic");
    };
    for (int c = 0; c < kChannelCount; ++c) {
      const bool output = c == static_cast<int>(Channel::kOutput);
      if (o.write[c]) {
        const dds_entity_t topic =
            topic_named(output ? "output_" + std::to_string(o.output_sender) : channel_name(c));
        e_->writers[c] = check(dds_create_writer(e_->participant, topic, channel_qos(c, o, false).get(), nullptr),
                               "create_writer");
      }
      if (!o.read[c]) continue;
      std::vector<std::string> names;
      if (output) {
        for (std::uint32_t sender : o.output_subscriptions) names.push_back("output_" + std::to_string(sender));
      } else {
        names.push_back(channel_name(c));
      }
      for (const std::string& name : names) {
        const bool listened = output && stamp_arrivals;
        Listener listener(nullptr, &dds_delete_listener);
        if (listened) {
          ArrivalQueue& queue = e_->arrivals[e_->readers[c].size()];
          queue.set_wake(e_->arrived);
          listener.reset(dds_create_listener(&queue));
          dds_lset_data_available(listener.get(), &ArrivalQueue::on_data_available);
        }
        const dds_entity_t reader = check(
            dds_create_reader(e_->participant, topic_named(name), channel_qos(c, o, true).get(), listener.get()),
            "create_reader");
        e_->readers[c].push_back(reader);
        if (listened) continue;  // its listener empties it, and sets e_->arrived instead
        const dds_entity_t condition = check(dds_create_readcondition(reader, DDS_ANY_STATE), "create_readcondition");
        check(dds_waitset_attach(e_->waitset, condition, c), "waitset_attach");
      }
    }
    if (o.ros2_mirror && o.write[static_cast<int>(Channel::kOutput)]) {
      // ROS 2 names: topic "rt/" + the ROS topic, type <package>::msg::dds_::<Message>_.
      topic_in_setup = "rt/tasksync/agent_" + std::to_string(o.output_sender) + "/output";
      const dds_entity_t topic = check(dds_create_topic(e_->participant, &tasksync_msgs_msg_dds__AgentOutput__desc,
                                                        topic_in_setup.c_str(), nullptr, nullptr),
                                       "create_topic");
      Qos qos = make_qos();
      dds_qset_reliability(qos.get(), DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
      dds_qset_history(qos.get(), DDS_HISTORY_KEEP_LAST, 10);
      e_->ros2_writer = check(dds_create_writer(e_->participant, topic, qos.get(), nullptr), "create_writer");
      e_->ros2_agent = o.output_sender;
    }
  } catch (const std::exception& e) {
    const std::string security_errors = security_log ? security_log->errors() : "";
    if (e_->participant > 0) report(dds_delete(e_->participant), "delete participant");
    if (e_->domain > 0) report(dds_delete(e_->domain), "delete domain");
    // Cyclone refuses a participant with a bare error and logs why; an endpoint, with a code.
    if (o.security && (!security_errors.empty() || dynamic_cast<const SecurityError*>(&e))) {
      const DdsSecurity& s = *o.security;
      throw SecurityError(std::string(e.what()) + ": DDS Security refused identity " + s.identity_certificate +
                          (topic_in_setup.empty()
                               ? ": " + security_errors + " (governance " + s.governance + ", permissions " +
                                     s.permissions + ")"
                               : " on topic " + topic_in_setup + ": not granted by " + s.permissions));
    }
    throw;
  }
  if (security_log) security_log->pass_on();
  // Not alive until a writer is matched and asserts its liveliness.
  e_->senders.assign(e_->readers[static_cast<int>(Channel::kOutput)].size(), SenderStatus{false, {}});
}

DdsTransport::~DdsTransport() {
  // Listened readers first: deleting one waits for its listener, so none runs once the guard
  // condition it sets is gone with the participant.
  if (!e_->arrivals.empty()) {
    for (const dds_entity_t reader : e_->readers[static_cast<int>(Channel::kOutput)]) {
      report(dds_delete(reader), "delete reader");
    }
  }
  report(dds_delete(e_->participant), "delete participant");  // deletes every child entity
  if (e_->domain > 0) report(dds_delete(e_->domain), "delete domain");
}

bool DdsTransport::publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) {
  const dds_entity_t writer = e_->writers[static_cast<int>(channel)];
  if (writer <= 0) throw std::logic_error("publish on a channel this transport does not write");
  tasksync_Envelope message{};
  message.key = key;
  message.payload._buffer = const_cast<std::uint8_t*>(bytes.data());  // not freed: _release false
  message.payload._length = message.payload._maximum = static_cast<std::uint32_t>(bytes.size());
  message.payload._release = false;
  const dds_return_t rc = dds_write(writer, &message);
  // No room at a reliable reader in time: telemetry and outputs may be dropped (telemetry's
  // publisher counts it); control may not, a lost READY, START or STOP would go unnoticed.
  // (Cyclone never blocks a keep-last writer such as control's: there only other errors throw.)
  if (rc == DDS_RETCODE_TIMEOUT && channel != Channel::kControl && channel != Channel::kStatus) return false;
  // The name is built only on failure: publishing must not allocate.
  if (rc < 0) check(rc, ("write on " + std::string(channel_name(static_cast<int>(channel)))).c_str());
  return true;
}

void DdsTransport::flush() {
  for (const dds_entity_t writer : e_->writers) {
    if (writer > 0) dds_write_flush(writer);  // returns nothing to check in Cyclone 0.10
  }
  if (e_->ros2_writer > 0) dds_write_flush(e_->ros2_writer);
}

void DdsTransport::publish_ros2_output(std::int64_t stamp_ns, std::int64_t step, std::span<const double> r,
                                       std::span<const double> x) {
  if (e_->ros2_writer <= 0) throw std::logic_error("publish_ros2_output without DdsOptions::ros2_mirror");
  tasksync_msgs_msg_dds__AgentOutput_ m{};
  m.stamp_.sec_ = static_cast<std::int32_t>(stamp_ns / 1'000'000'000);
  m.stamp_.nanosec_ = static_cast<std::uint32_t>(stamp_ns % 1'000'000'000);
  m.agent_id_ = e_->ros2_agent;
  m.step_ = step;
  // Borrowed, not freed (_release false), as publish() does with its payload.
  m.r_._buffer = const_cast<double*>(r.data());
  m.r_._length = m.r_._maximum = static_cast<std::uint32_t>(r.size());
  m.x_._buffer = const_cast<double*>(x.data());
  m.x_._length = m.x_._maximum = static_cast<std::uint32_t>(x.size());
  m.r_._release = m.x_._release = false;
  // A keep-last writer never blocks; only a failing DDS throws, named without allocating before.
  const dds_return_t rc = dds_write(e_->ros2_writer, &m);
  if (rc < 0) check(rc, "write on the ROS 2 mirror");
}

int DdsTransport::take(Channel channel, Sink& sink) {
  int total = 0;
  if (channel == Channel::kOutput && !e_->arrivals.empty()) {
    for (ArrivalQueue& queue : e_->arrivals) total += queue.hand_over(sink);
    return total;
  }
  auto& pending = e_->pending[static_cast<int>(channel)];
  while (!pending.empty()) {
    const Entities::Message message = std::move(pending.front());
    pending.pop_front();  // first: the message a sink throws on counts as taken
    sink.on_message(message.key, message.bytes, message.taken_ns);
    ++total;
  }
  static_assert(kMaxTakePerReader % Loan::kBatch == 0);
  for (const dds_entity_t reader : e_->readers[static_cast<int>(channel)]) {
    bool full = true;
    for (int batch = 0; full && batch < kMaxTakePerReader / Loan::kBatch; ++batch) {
      Loan loan(reader);
      const std::int64_t taken_ns = realtime_ns();  // what arrived is stamped when taken
      full = loan.size() == Loan::kBatch;
      for (int i = 0; i < loan.size(); ++i) {
        if (!loan[i]) continue;
        try {
          sink.on_message(loan[i]->key, {loan[i]->payload._buffer, loan[i]->payload._length}, taken_ns);
        } catch (...) {
          // DDS holds these no more: keep them for the next take(), as the in-memory bus does.
          for (int rest = i + 1; rest < loan.size(); ++rest) {
            if (const tasksync_Envelope* m = loan[rest]) {
              pending.push_back({m->key, {m->payload._buffer, m->payload._buffer + m->payload._length}, taken_ns});
            }
          }
          throw;
        }
        ++total;
      }
      loan.give_back();
    }
  }
  return total;
}

void DdsTransport::wait(std::chrono::milliseconds timeout) {
  dds_attach_t triggered[kChannelCount];
  check(dds_waitset_wait(e_->waitset, triggered, kChannelCount, DDS_MSECS(timeout.count())), "waitset_wait");
  // After waking: an arrival from now on sets it again, one before was filed for the caller's take.
  if (e_->arrived > 0) check(dds_set_guardcondition(e_->arrived, false), "set_guardcondition");
}

int DdsTransport::matched_readers(Channel channel) const {
  const dds_entity_t writer = e_->writers[static_cast<int>(channel)];
  if (writer <= 0) return 0;
  dds_publication_matched_status_t status;
  check(dds_get_publication_matched_status(writer, &status), "get_publication_matched_status");
  return static_cast<int>(status.current_count);
}

int DdsTransport::matched_writers(Channel channel) const {
  int total = 0;
  for (const dds_entity_t reader : e_->readers[static_cast<int>(channel)]) {
    dds_subscription_matched_status_t status;
    check(dds_get_subscription_matched_status(reader, &status), "get_subscription_matched_status");
    total += static_cast<int>(status.current_count);
  }
  return total;
}

SenderStatus DdsTransport::sender_status(std::size_t subscription) {
  const dds_entity_t reader = e_->readers[static_cast<int>(Channel::kOutput)].at(subscription);
  SenderStatus& s = e_->senders[subscription];
  dds_liveliness_changed_status_t liveliness;
  check(dds_get_liveliness_changed_status(reader, &liveliness), "get_liveliness_changed_status");
  const bool alive = liveliness.alive_count > 0;
  if (s.alive && !alive) ++s.counters.liveliness_lost;
  s.alive = alive;
  dds_requested_deadline_missed_status_t deadline;
  check(dds_get_requested_deadline_missed_status(reader, &deadline), "get_requested_deadline_missed_status");
  s.counters.deadline_missed = static_cast<long>(deadline.total_count);
  if (!e_->arrivals.empty()) s.counters.arrivals_overflowed = e_->arrivals[subscription].overflowed();
  return s;
}

QosSummary DdsTransport::qos(Channel channel, bool reader) const {
  const auto& readers = e_->readers[static_cast<int>(channel)];
  const dds_entity_t entity = reader ? (readers.empty() ? 0 : readers.front()) : e_->writers[static_cast<int>(channel)];
  if (entity <= 0) throw std::logic_error("no endpoint on this channel");
  const Qos owned = make_qos();
  dds_qos_t* qos = owned.get();
  check(dds_get_qos(entity, qos), "get_qos");
  QosSummary out;
  dds_reliability_kind_t reliability;
  dds_duration_t blocking;
  dds_history_kind_t history;
  int32_t depth = 0;
  dds_durability_kind_t durability;
  if (dds_qget_reliability(qos, &reliability, &blocking)) out.reliable = reliability == DDS_RELIABILITY_RELIABLE;
  if (dds_qget_history(qos, &history, &depth)) {
    out.keep_all = history == DDS_HISTORY_KEEP_ALL;
    out.depth = depth;
  }
  if (dds_qget_durability(qos, &durability)) out.transient_local = durability == DDS_DURABILITY_TRANSIENT_LOCAL;
  return out;
}

void DdsTransport::set_user_data(const std::string& text) {
  const Qos owned = make_qos();
  dds_qset_userdata(owned.get(), text.data(), text.size());
  check(dds_set_qos(e_->participant, owned.get()), "set_qos (participant user data)");
}

std::vector<std::string> DdsTransport::peers_user_data() {
  if (e_->participants <= 0) {
    // A built-in topic's reader starts with every participant discovery knows already.
    e_->participants = check(dds_create_reader(e_->participant, DDS_BUILTIN_TOPIC_DCPSPARTICIPANT, nullptr, nullptr),
                             "create_reader (DCPSParticipant)");
  }
  dds_guid_t own;
  check(dds_get_guid(e_->participant, &own), "get_guid");
  std::vector<std::string> out;
  // Read, not take: each call sees the participants alive now, with their newest USER_DATA; as
  // many as one host's participant indices allow, several times over.
  constexpr int kMaxPeers = 1024;
  std::vector<void*> samples(kMaxPeers, nullptr);  // a null first entry asks Cyclone for a loan
  std::vector<dds_sample_info_t> infos(kMaxPeers);
  const int n = check(dds_read_mask(e_->participants, samples.data(), infos.data(), kMaxPeers, kMaxPeers,
                                    DDS_ANY_SAMPLE_STATE | DDS_ANY_VIEW_STATE | DDS_ALIVE_INSTANCE_STATE),
                      "read (DCPSParticipant)");
  for (int i = 0; i < n; ++i) {
    const auto* p = static_cast<const dds_builtintopic_participant_t*>(samples[i]);
    if (!infos[i].valid_data || std::equal(std::begin(p->key.v), std::end(p->key.v), std::begin(own.v))) continue;
    void* value = nullptr;
    size_t size = 0;
    std::string text;
    if (dds_qget_userdata(p->qos, &value, &size) && value) {
      text.assign(static_cast<const char*>(value), size);
      dds_free(value);
    }
    out.push_back(std::move(text));
  }
  if (n > 0) check(dds_return_loan(e_->participants, samples.data(), n), "return_loan (DCPSParticipant)");
  return out;
}

}  // namespace tasksync::transport
