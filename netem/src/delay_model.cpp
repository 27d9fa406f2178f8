#include "tasksync/netem/delay_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tasksync::netem {

DelayModel::DelayModel(double offset, std::vector<SinusoidTerm> terms)
    : offset_(offset), terms_(std::move(terms)) {
  bool finite = std::isfinite(offset_);
  for (const SinusoidTerm& term : terms_) {
    finite = finite && std::isfinite(term.amplitude) && std::isfinite(term.omega) &&
             std::isfinite(term.phase);
  }
  if (!finite) throw std::invalid_argument("delay: every number must be finite");
  if (lower_bound() < 0.0) {
    throw std::invalid_argument("delay: offset " + std::to_string(offset_) +
                                " s is smaller than the sum of the amplitudes, so T(t) would go "
                                "negative (a sample used before it was sent)");
  }
}

DelayModel DelayModel::from_trace(std::vector<TracePoint> trace) {
  if (trace.empty()) throw std::invalid_argument("delay trace: expected at least one point");
  for (std::size_t k = 0; k < trace.size(); ++k) {
    if (!std::isfinite(trace[k].t) || !std::isfinite(trace[k].delay) || trace[k].delay < 0.0) {
      throw std::invalid_argument("delay trace: point " + std::to_string(k + 1) +
                                  ": expected finite numbers and a delay >= 0");
    }
    if (k > 0 && !(trace[k].t > trace[k - 1].t)) {
      throw std::invalid_argument("delay trace: point " + std::to_string(k + 1) + ": times must increase");
    }
  }
  DelayModel model;
  model.trace_ = std::move(trace);
  return model;
}

double DelayModel::mean() const {
  if (trace_.empty()) return offset_;
  if (trace_.size() == 1) return trace_[0].delay;
  double area = 0.0;
  for (std::size_t k = 1; k < trace_.size(); ++k) {
    area += 0.5 * (trace_[k].delay + trace_[k - 1].delay) * (trace_[k].t - trace_[k - 1].t);
  }
  return area / (trace_.back().t - trace_.front().t);
}

double DelayModel::at(double t) const {
  if (!trace_.empty()) {
    if (t <= trace_.front().t) return trace_.front().delay;
    if (t >= trace_.back().t) return trace_.back().delay;
    const auto next = std::upper_bound(trace_.begin(), trace_.end(), t,
                                       [](double value, const TracePoint& p) { return value < p.t; });
    const TracePoint& a = *(next - 1);
    return a.delay + (next->delay - a.delay) * (t - a.t) / (next->t - a.t);
  }
  double value = offset_;
  for (const SinusoidTerm& term : terms_) value += term.amplitude * std::sin(term.omega * t + term.phase);
  return value;
}

double DelayModel::rate(double t) const {
  if (!trace_.empty()) {
    if (t <= trace_.front().t || t >= trace_.back().t) return 0.0;
    const auto next = std::upper_bound(trace_.begin(), trace_.end(), t,
                                       [](double value, const TracePoint& p) { return value < p.t; });
    const TracePoint& a = *(next - 1);
    return (next->delay - a.delay) / (next->t - a.t);
  }
  double value = 0.0;
  for (const SinusoidTerm& term : terms_) value += term.amplitude * term.omega * std::cos(term.omega * t + term.phase);
  return value;
}

double DelayModel::lower_bound() const {
  if (!trace_.empty()) {
    return std::min_element(trace_.begin(), trace_.end(), [](auto& a, auto& b) { return a.delay < b.delay; })->delay;
  }
  double sum = 0.0;
  for (const SinusoidTerm& term : terms_) sum += std::abs(term.amplitude);
  return offset_ - sum;
}

double DelayModel::upper_bound() const {
  if (!trace_.empty()) {
    return std::max_element(trace_.begin(), trace_.end(), [](auto& a, auto& b) { return a.delay < b.delay; })->delay;
  }
  return 2.0 * offset_ - lower_bound();
}

double DelayModel::rate_bound() const {
  if (!trace_.empty()) {
    double steepest = 0.0;
    for (std::size_t k = 1; k < trace_.size(); ++k) {
      steepest = std::max(steepest, (trace_[k].delay - trace_[k - 1].delay) / (trace_[k].t - trace_[k - 1].t));
    }
    return steepest;
  }
  double sum = 0.0;
  for (const SinusoidTerm& term : terms_) sum += std::abs(term.amplitude * term.omega);
  return sum;
}

}  // namespace tasksync::netem
