#pragma once
// In-process transport for unit tests: every MemoryTransport on one MemoryBus sees what the
// others publish (and what it publishes itself, as a DDS reader of its own participant does), in
// order, with nothing lost, each message stamped on arrival when it is published. Like the DDS
// transport, an endpoint may read only some senders' outputs. A test plays the rest of a group through the bus's peers hook, run whenever an
// endpoint takes or waits, so a process under test and its stand-in peers share one thread.

#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <vector>

#include "tasksync/transport/transport.hpp"

namespace tasksync::transport {

class MemoryTransport;

class MemoryBus {
 public:
  /// A new endpoint on this bus; the bus must outlive it.
  /// @param output_subscriptions the senders whose outputs it reads (sender_status() is indexed
  ///        by this list); empty: every sender's.
  std::unique_ptr<MemoryTransport> connect(std::vector<std::uint32_t> output_subscriptions = {});
  /// What the rest of the group does while an endpoint takes or waits; not re-entered when the
  /// hook itself takes or waits.
  void set_peers(std::function<void()> peers) { peers_ = std::move(peers); }
  /// The clock messages are stamped with on arrival [ns]; realtime_ns() unless a test sets its own.
  void set_clock(std::function<std::int64_t()> clock) { clock_ = std::move(clock); }

 private:
  friend class MemoryTransport;
  void run_peers();
  std::vector<MemoryTransport*> endpoints_;
  std::function<void()> peers_;
  std::function<std::int64_t()> clock_ = realtime_ns;
  bool in_peers_ = false;
};

class MemoryTransport final : public Transport {
 public:
  MemoryTransport(MemoryBus& bus, std::vector<std::uint32_t> output_subscriptions);
  ~MemoryTransport() override;

  bool publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) override;
  int take(Channel channel, Sink& sink) override;
  void flush() override {}
  /// Runs the peers hook; never blocks.
  void wait(std::chrono::milliseconds) override { bus_.run_peers(); }
  /// The other endpoints on the bus (every endpoint reads and writes every channel).
  int matched_readers(Channel) const override;
  int matched_writers(Channel) const override;
  SenderStatus sender_status(std::size_t subscription) override { return senders_.at(subscription); }
  /// What sender_status() reports from now on: a test's stand-in for DDS liveliness.
  void set_sender_status(std::size_t subscription, SenderStatus status) { senders_.at(subscription) = status; }

 private:
  struct Message {
    std::uint32_t key;
    std::vector<std::uint8_t> bytes;
    std::int64_t arrival_ns;
  };
  bool reads(Channel channel, std::uint32_t key) const;

  MemoryBus& bus_;
  std::vector<std::uint32_t> output_subscriptions_;
  std::vector<SenderStatus> senders_;
  std::deque<Message> inbox_[kChannelCount];
};

}  // namespace tasksync::transport
