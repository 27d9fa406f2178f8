#include "tasksync/plant/simulated_arm.hpp"

#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace tasksync {

SimulatedArm::SimulatedArm(const ArmModel& model, const ArmState& initial, int substeps,
                           DeviceEffects effects)
    : effects_(std::move(effects)),
      limits_(model.joint_limits()),
      plant_(model, substeps, effects_.friction),
      state_(initial),
      applied_(VecQ::Zero(model.dof())),
      external_(VecQ::Zero(model.dof())) {
  const int n = model.dof();
  for (auto [v, name] : {std::pair{&initial.q, "q"}, {&initial.qdot, "qdot"}}) {
    if (v->size() != n) {
      throw std::invalid_argument(std::string("simulated arm: initial ") + name + ": expected " +
                                  std::to_string(n) + " entries, got " + std::to_string(v->size()));
    }
  }
  if (effects_.torque_limit.size() != 0 &&
      (effects_.torque_limit.size() != n || !(effects_.torque_limit.array() > 0.0).all())) {
    throw std::invalid_argument("simulated arm: torque_limit needs one positive entry per joint");
  }
  if (!(effects_.encoder_resolution >= 0.0) || !(effects_.velocity_cutoff_hz >= 0.0)) {
    throw std::invalid_argument("simulated arm: encoder_resolution and velocity_cutoff_hz must be >= 0");
  }
  // The device starts as it was placed: sensed rates are the initial rates.
  sensed_ = state_;
  if (effects_.encoder_resolution > 0.0) {
    for (int j = 0; j < n; ++j) {
      sensed_.q[j] = effects_.encoder_resolution * std::round(state_.q[j] / effects_.encoder_resolution);
    }
  }
  previous_angles_ = sensed_.q;
}

void SimulatedArm::command(const VecQ& u) {
  assert(u.size() == applied_.size());
  applied_ = u;
  if (effects_.torque_limit.size() != 0) {
    applied_ = applied_.cwiseMax(-effects_.torque_limit).cwiseMin(effects_.torque_limit);
  }
}

void SimulatedArm::push(const VecQ& tau_ext) {
  assert(tau_ext.size() == external_.size());
  external_ = tau_ext;
}

void SimulatedArm::tick(double dt) {
  plant_.advance(state_, applied_ + external_, dt);
  // Mechanical stops: a joint that reaches its limit stops there (inelastic contact).
  for (int j = 0; j < state_.q.size(); ++j) {
    if (state_.q[j] < limits_.lower[j]) {
      state_.q[j] = limits_.lower[j];
      state_.qdot[j] = std::max(state_.qdot[j], 0.0);
    } else if (state_.q[j] > limits_.upper[j]) {
      state_.q[j] = limits_.upper[j];
      state_.qdot[j] = std::min(state_.qdot[j], 0.0);
    }
  }
  sense(dt);
}

void SimulatedArm::sense(double dt) {
  const double quantum = effects_.encoder_resolution;
  for (int j = 0; j < state_.q.size(); ++j) {
    sensed_.q[j] = quantum > 0.0 ? quantum * std::round(state_.q[j] / quantum) : state_.q[j];
  }
  if (effects_.velocity_cutoff_hz > 0.0) {
    // First-order low-pass of the backward difference, discretized exactly for the period dt.
    const double alpha = 1.0 - std::exp(-2.0 * std::numbers::pi * effects_.velocity_cutoff_hz * dt);
    sensed_.qdot += alpha * ((sensed_.q - previous_angles_) / dt - sensed_.qdot);
  } else {
    sensed_.qdot = state_.qdot;
  }
  previous_angles_ = sensed_.q;
}

}  // namespace tasksync
