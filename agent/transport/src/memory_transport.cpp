#include "tasksync/transport/memory_transport.hpp"

#include <algorithm>

namespace tasksync::transport {

std::unique_ptr<MemoryTransport> MemoryBus::connect(std::vector<std::uint32_t> output_subscriptions) {
  return std::make_unique<MemoryTransport>(*this, std::move(output_subscriptions));
}

void MemoryBus::run_peers() {
  if (!peers_ || in_peers_) return;
  in_peers_ = true;
  peers_();
  in_peers_ = false;
}

MemoryTransport::MemoryTransport(MemoryBus& bus, std::vector<std::uint32_t> output_subscriptions)
    : bus_(bus), output_subscriptions_(std::move(output_subscriptions)), senders_(output_subscriptions_.size()) {
  bus_.endpoints_.push_back(this);
}

MemoryTransport::~MemoryTransport() {
  auto& e = bus_.endpoints_;
  e.erase(std::remove(e.begin(), e.end(), this), e.end());
}

bool MemoryTransport::reads(Channel channel, std::uint32_t key) const {
  return channel != Channel::kOutput || output_subscriptions_.empty() ||
         std::find(output_subscriptions_.begin(), output_subscriptions_.end(), key) != output_subscriptions_.end();
}

bool MemoryTransport::publish(Channel channel, std::uint32_t key, std::span<const std::uint8_t> bytes) {
  const std::int64_t arrival_ns = bus_.clock_();  // delivery is immediate: publish is arrival
  for (MemoryTransport* endpoint : bus_.endpoints_) {
    if (!endpoint->reads(channel, key)) continue;
    endpoint->inbox_[static_cast<int>(channel)].push_back({key, {bytes.begin(), bytes.end()}, arrival_ns});
  }
  return true;
}

int MemoryTransport::take(Channel channel, Sink& sink) {
  bus_.run_peers();
  auto& inbox = inbox_[static_cast<int>(channel)];
  int count = 0;
  while (!inbox.empty()) {
    const Message message = std::move(inbox.front());
    inbox.pop_front();
    sink.on_message(message.key, message.bytes, message.arrival_ns);
    ++count;
  }
  return count;
}

int MemoryTransport::matched_readers(Channel) const { return static_cast<int>(bus_.endpoints_.size()) - 1; }
int MemoryTransport::matched_writers(Channel) const { return static_cast<int>(bus_.endpoints_.size()) - 1; }

}  // namespace tasksync::transport
