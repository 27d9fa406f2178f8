#include "tasksync/transport/memory_transport.hpp"

#include <algorithm>

namespace tasksync::transport {

std::unique_ptr<MemoryTransport> MemoryBus::connect() { return std::make_unique<MemoryTransport>(*this); }

MemoryTransport::MemoryTransport(MemoryBus& bus) : bus_(bus) { bus_.endpoints_.push_back(this); }

MemoryTransport::~MemoryTransport() {
  auto& e = bus_.endpoints_;
  e.erase(std::remove(e.begin(), e.end(), this), e.end());
}

bool MemoryTransport::publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) {
  for (MemoryTransport* endpoint : bus_.endpoints_) {
    endpoint->inbox_[static_cast<int>(channel)].push_back({key, {bytes.begin(), bytes.end()}});
  }
  return true;
}

int MemoryTransport::take(Channel channel, Sink& sink) {
  auto& inbox = inbox_[static_cast<int>(channel)];
  int count = 0;
  while (!inbox.empty()) {
    const Message message = std::move(inbox.front());
    inbox.pop_front();
    sink.on_message(message.key, message.bytes);
    ++count;
  }
  return count;
}

int MemoryTransport::matched_readers(Channel) const { return static_cast<int>(bus_.endpoints_.size()); }
int MemoryTransport::matched_writers(Channel) const { return static_cast<int>(bus_.endpoints_.size()); }

}  // namespace tasksync::transport
