#include "tasksync/transport/dds_transport.hpp"

#include <dds/dds.h>

#include <cstdlib>
#include <stdexcept>

#include "envelope.h"
#include "loopback_config.hpp"

namespace tasksync::transport {
namespace {

/// Every Cyclone return code passes through here (STYLE 5).
dds_entity_t check(dds_entity_t rc, const char* what) {
  if (rc < 0) throw std::runtime_error(std::string("DDS ") + what + " failed: " + dds_strretcode(rc));
  return rc;
}

const char* channel_name(int c) {
  static const char* const names[kChannelCount] = {"output", "telemetry", "control"};
  return names[c];
}

/// QoS per topic, documented in docs/transport.md.
dds_qos_t* channel_qos(int c, bool realtime_outputs, bool reader) {
  dds_qos_t* qos = dds_create_qos();
  if (c == static_cast<int>(Channel::kOutput) && realtime_outputs) {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, reader ? kRealtimeOutputDepth : 1);
  } else if (c == static_cast<int>(Channel::kControl)) {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(10));
    dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);  // last message per key (agent)
  } else {
    // Virtual-clock outputs and all telemetry: nothing may be lost; a slow reader throttles.
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(30));
    dds_qset_history(qos, DDS_HISTORY_KEEP_ALL, 0);
  }
  return qos;
}

}  // namespace

const char* loopback_config() { return kLoopbackConfig; }

struct DdsTransport::Entities {
  dds_entity_t domain = 0;
  dds_entity_t participant = 0;
  dds_entity_t waitset = 0;
  std::array<dds_entity_t, kChannelCount> writers{};
  std::array<std::vector<dds_entity_t>, kChannelCount> readers;  ///< outputs: one per sender
};

DdsTransport::DdsTransport(const DdsOptions& o) : e_(std::make_unique<Entities>()) {
  const char* env = std::getenv("CYCLONEDDS_URI");
  const std::string config = !o.config.empty() ? o.config : (env && *env) ? std::string() : kLoopbackConfig;
  if (!config.empty()) {
    // An explicit configuration for this process's domain; if another transport of this process
    // created the domain already, it is shared.
    const dds_entity_t domain = dds_create_domain(o.domain, config.c_str());
    if (domain >= 0) e_->domain = domain;
    else if (domain != DDS_RETCODE_PRECONDITION_NOT_MET) check(domain, "create_domain");
  }
  dds_write_set_batch(o.batch_writes);
  try {
    e_->participant = check(dds_create_participant(o.domain, nullptr, nullptr), "create_participant");
    e_->waitset = check(dds_create_waitset(e_->participant), "create_waitset");
    const std::string prefix = "tasksync_" + o.run_id + "_";
    auto topic_named = [&](const std::string& name) {
      return check(dds_create_topic(e_->participant, &tasksync_Envelope_desc, (prefix + name).c_str(), nullptr, nullptr),
                   "create_topic");
    };
    for (int c = 0; c < kChannelCount; ++c) {
      const bool output = c == static_cast<int>(Channel::kOutput);
      if (o.write[c]) {
        const dds_entity_t topic =
            topic_named(output ? "output_" + std::to_string(o.output_sender) : channel_name(c));
        dds_qos_t* qos = channel_qos(c, o.realtime_outputs, false);
        e_->writers[c] = dds_create_writer(e_->participant, topic, qos, nullptr);
        dds_delete_qos(qos);
        check(e_->writers[c], "create_writer");
      }
      if (!o.read[c]) continue;
      std::vector<std::string> names;
      if (output) {
        for (std::uint32_t sender : o.output_subscriptions) names.push_back("output_" + std::to_string(sender));
      } else {
        names.push_back(channel_name(c));
      }
      for (const std::string& name : names) {
        dds_qos_t* qos = channel_qos(c, o.realtime_outputs, true);
        const dds_entity_t reader = dds_create_reader(e_->participant, topic_named(name), qos, nullptr);
        dds_delete_qos(qos);
        check(reader, "create_reader");
        e_->readers[c].push_back(reader);
        const dds_entity_t condition = check(dds_create_readcondition(reader, DDS_ANY_STATE), "create_readcondition");
        check(dds_waitset_attach(e_->waitset, condition, c), "waitset_attach");
      }
    }
  } catch (...) {
    if (e_->participant > 0) dds_delete(e_->participant);
    if (e_->domain > 0) dds_delete(e_->domain);
    throw;
  }
}

DdsTransport::~DdsTransport() {
  dds_delete(e_->participant);  // deletes every child entity
  if (e_->domain > 0) dds_delete(e_->domain);
}

void DdsTransport::publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) {
  const dds_entity_t writer = e_->writers[static_cast<int>(channel)];
  if (writer <= 0) throw std::logic_error("publish on a channel this transport does not write");
  tasksync_Envelope message{};
  message.key = key;
  message.payload._buffer = const_cast<std::uint8_t*>(bytes.data());  // not freed: _release false
  message.payload._length = message.payload._maximum = static_cast<std::uint32_t>(bytes.size());
  message.payload._release = false;
  check(dds_write(writer, &message), "write");
}

void DdsTransport::flush() {
  for (const dds_entity_t writer : e_->writers) {
    if (writer > 0) dds_write_flush(writer);
  }
}

int DdsTransport::take(Channel channel, Sink& sink) {
  constexpr int kBatch = 64;
  int total = 0;
  for (const dds_entity_t reader : e_->readers[static_cast<int>(channel)]) {
    for (int n = kBatch; n == kBatch;) {
      void* samples[kBatch] = {nullptr};  // loaned by Cyclone
      dds_sample_info_t infos[kBatch];
      n = check(dds_take(reader, samples, infos, kBatch, kBatch), "take");
      for (int i = 0; i < n; ++i) {
        if (!infos[i].valid_data) continue;
        const auto* message = static_cast<const tasksync_Envelope*>(samples[i]);
        sink.on_message(message->key, {message->payload._buffer, message->payload._length});
        ++total;
      }
      if (n > 0) dds_return_loan(reader, samples, n);
    }
  }
  return total;
}

void DdsTransport::wait(std::chrono::milliseconds timeout) {
  dds_attach_t triggered[kChannelCount];
  check(dds_waitset_wait(e_->waitset, triggered, kChannelCount, DDS_MSECS(timeout.count())), "waitset_wait");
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

QosSummary DdsTransport::qos(Channel channel, bool reader) const {
  const auto& readers = e_->readers[static_cast<int>(channel)];
  const dds_entity_t entity = reader ? (readers.empty() ? 0 : readers.front()) : e_->writers[static_cast<int>(channel)];
  if (entity <= 0) throw std::logic_error("no endpoint on this channel");
  dds_qos_t* qos = dds_create_qos();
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
  dds_delete_qos(qos);
  return out;
}

}  // namespace tasksync::transport
