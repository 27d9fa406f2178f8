#pragma once
// In-process transport for unit tests: every MemoryTransport on one MemoryBus sees what the
// others publish, in order, with nothing lost.

#include <cstdint>
#include <deque>
#include <memory>
#include <vector>

#include "tasksync/transport/transport.hpp"

namespace tasksync::transport {

class MemoryTransport;

class MemoryBus {
 public:
  /// A new endpoint on this bus; the bus must outlive it.
  std::unique_ptr<MemoryTransport> connect();

 private:
  friend class MemoryTransport;
  std::vector<MemoryTransport*> endpoints_;
};

class MemoryTransport final : public Transport {
 public:
  explicit MemoryTransport(MemoryBus& bus);
  ~MemoryTransport() override;

  bool publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) override;
  int take(Channel channel, Sink& sink) override;
  void flush() override {}
  void wait(std::chrono::milliseconds) override {}
  int matched_readers(Channel) const override;
  int matched_writers(Channel) const override;
  SenderStatus sender_status(std::size_t) override { return {}; }

 private:
  struct Message {
    std::uint32_t key;
    std::vector<std::uint8_t> bytes;
  };
  MemoryBus& bus_;
  std::deque<Message> inbox_[kChannelCount];
};

}  // namespace tasksync::transport
