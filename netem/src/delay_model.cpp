#include "tasksync/netem/delay_model.hpp"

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

double DelayModel::at(double t) const {
  double value = offset_;
  for (const SinusoidTerm& term : terms_) value += term.amplitude * std::sin(term.omega * t + term.phase);
  return value;
}

double DelayModel::lower_bound() const {
  double sum = 0.0;
  for (const SinusoidTerm& term : terms_) sum += std::abs(term.amplitude);
  return offset_ - sum;
}

double DelayModel::upper_bound() const { return 2.0 * offset_ - lower_bound(); }

double DelayModel::rate_bound() const {
  double sum = 0.0;
  for (const SinusoidTerm& term : terms_) sum += std::abs(term.amplitude * term.omega);
  return sum;
}

}  // namespace tasksync::netem
