#pragma once
// The netem shim, receive side: holds each sample until the link model says it is due, then
// releases it, in due order. Fixed capacity, no allocation after construction.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace tasksync::netem {

template <typename Value>
struct TimedSample {
  long step = 0;
  double send_time = 0.0;  ///< [s]
  double due = 0.0;        ///< release time [s]
  Value value;
};

template <typename Value>
class Shim {
 public:
  /// @param capacity samples held at once: the longest delay over the send period, plus margin.
  explicit Shim(std::size_t capacity) { held_.reserve(capacity); }

  /// Holds a sample until `due`. Returns false (and drops it) when the shim is full.
  bool hold(long step, double send_time, double due, const Value& value) {
    if (held_.size() == held_.capacity()) return false;
    held_.push_back({step, send_time, due, value});
    std::push_heap(held_.begin(), held_.end(), later);
    return true;
  }

  /// Passes every sample due by `now` to deliver(const TimedSample&), earliest due first.
  template <typename Deliver>
  int release(double now, Deliver&& deliver) {
    int count = 0;
    while (!held_.empty() && held_.front().due <= now) {
      std::pop_heap(held_.begin(), held_.end(), later);
      deliver(held_.back());
      held_.pop_back();
      ++count;
    }
    return count;
  }

  std::size_t held() const { return held_.size(); }

 private:
  /// Heap order: the earliest due on top; equal dues by send order, so release is deterministic.
  static bool later(const TimedSample<Value>& a, const TimedSample<Value>& b) {
    return a.due > b.due || (a.due == b.due && a.step > b.step);
  }
  std::vector<TimedSample<Value>> held_;
};

}  // namespace tasksync::netem
