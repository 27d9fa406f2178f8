#pragma once
// Bounded history of one sender's samples, read back at a past time by linear interpolation.

#include <algorithm>
#include <cassert>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <vector>

namespace tasksync::netem {

/// Ring buffer of (send time, value) in increasing send time. `Value` needs `a + (b - a) * w`.
/// Memory is fixed at construction: the oldest sample is overwritten when full.
template <typename Value>
class SampleHistory {
 public:
  /// @param capacity samples kept; must cover the longest delay divided by the send period, + 2.
  explicit SampleHistory(std::size_t capacity) : times_(capacity), values_(capacity) {
    if (capacity < 2) throw std::invalid_argument("sample history: capacity must be >= 2");
  }

  std::size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }

  /// Appends a sample; send times must not decrease (asserted).
  void push(double send_time, const Value& value) {
    assert(empty() || send_time >= time(size_ - 1));
    const std::size_t slot = (head_ + size_) % times_.size();
    times_[slot] = send_time;
    values_[slot] = value;
    if (size_ < times_.size()) {
      ++size_;
    } else {
      head_ = (head_ + 1) % times_.size();
    }
  }

  /// Value at time t: linear interpolation between the two samples around t, the oldest sample
  /// before it (the paper's r_j(0) for t < 0) and the newest after it (held). Across a gap longer
  /// than `max_gap` (samples lost, a sender gone) the sample before the gap holds: values that
  /// never existed are not made up. Must not be empty.
  /// @param stands_for set to the time the value stands for: t, or the held sample's (optional).
  Value at(double t, double max_gap = std::numeric_limits<double>::infinity(), double* stands_for = nullptr) const {
    assert(!empty());
    double held = t;
    Value out;
    if (t < time(0)) {
      held = time(0);
      out = value(0);
    } else if (t >= time(size_ - 1)) {
      held = time(size_ - 1);
      out = value(size_ - 1);
    } else {
      // First index whose time is > t, found by binary search over the logical order.
      std::size_t lo = 0, hi = size_ - 1;
      while (lo < hi) {
        const std::size_t mid = (lo + hi) / 2;
        if (time(mid) <= t) lo = mid + 1; else hi = mid;
      }
      const double t0 = time(lo - 1), t1 = time(lo);
      if (t == t0 || t1 - t0 > max_gap) {
        held = t0;
        out = value(lo - 1);
      } else {
        const double w = (t - t0) / (t1 - t0);
        out = value(lo - 1) + (value(lo) - value(lo - 1)) * w;
      }
    }
    if (stands_for) *stands_for = held;
    return out;
  }

  /// Send time of the i-th oldest kept sample.
  double time(std::size_t i) const { return times_[(head_ + i) % times_.size()]; }
  const Value& value(std::size_t i) const { return values_[(head_ + i) % values_.size()]; }

 private:
  std::vector<double> times_;
  std::vector<Value> values_;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace tasksync::netem
