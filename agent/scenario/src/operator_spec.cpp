#include "tasksync/scenario/operator_spec.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "tasksync/scenario/config_node.hpp"

namespace tasksync {

void OperatorSpec::check(double dt) const {
  if (!(force.stiffness > 0.0)) throw FieldError("force.stiffness", "expected a positive stiffness [N/m]");
  if (!(force.damping >= 0.0)) throw FieldError("force.damping", "expected a damping >= 0 [N s/m]");
  if (!(force.max > 0.0)) throw FieldError("force.max", "expected a positive force [N]");
  if (!(speed > 0.0)) throw FieldError("limits.speed", "expected a positive speed [m/s]");
  if (!(rate >= 0.0 && rate <= 1.0 / dt + 1e-9)) {
    throw FieldError("limits.rate", "expected commands per second in [0, 1/dt = " + std::to_string(1.0 / dt) +
                                        "] (0: one per step)");
  }
  if (workspace_min.size() != workspace_max.size() || !(workspace_min.array() < workspace_max.array()).all()) {
    throw FieldError("limits.workspace.max", "expected max > min on every axis");
  }
  const std::pair<const char*, double> time_constants[] = {
      {"smoothing", smoothing}, {"release", release}, {"followers.smoothing", followers.smoothing}};
  for (const auto& [field, value] : time_constants) {
    if (!(value >= 2.0 * dt)) throw FieldError(field, "expected a time constant >= 2 dt [s]");
  }
}

std::string operator_csv_header(int task_dim) {
  std::string h = "step,t,seq,active";
  for (int a = 0; a < task_dim; ++a) h += ",target" + std::to_string(a);
  for (int a = 0; a < task_dim; ++a) h += ",applied" + std::to_string(a);
  h += ",clamped,rate_limited,send_time,wall_send_ns,wall_applied_ns\n";
  return h;
}

std::vector<OperatorTraceRow> read_operator_trace(const std::string& file, int task_dim) {
  const std::string refusal = file_refusal(file, kMaxDataFileBytes, "an operator trace");
  if (!refusal.empty()) throw std::runtime_error(file + ": " + refusal);
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read the operator trace");
  std::vector<OperatorTraceRow> rows;
  std::string line;
  std::getline(in, line);  // header
  if (line != operator_csv_header(task_dim).substr(0, operator_csv_header(task_dim).size() - 1)) {
    throw std::runtime_error(file + ":1: expected the header of a " + std::to_string(task_dim) +
                             "-D operator.csv: " + operator_csv_header(task_dim));
  }
  for (int number = 2; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    std::istringstream cells(line);
    std::string cell;
    std::vector<std::string> fields;
    while (std::getline(cells, cell, ',')) fields.push_back(cell);
    const std::size_t expected = 4 + 2 * static_cast<std::size_t>(task_dim) + 5;
    const auto fail = [&](const std::string& why) {
      throw std::runtime_error(file + ":" + std::to_string(number) + ": " + why);
    };
    if (fields.size() != expected) {
      fail("expected " + std::to_string(expected) + " columns, got " + std::to_string(fields.size()));
    }
    OperatorTraceRow row;
    try {
      row.step = std::stol(fields[0]);
      row.command.seq = std::stol(fields[2]);
      row.command.active = fields[3] == "1";
      row.command.target.resize(task_dim);
      // strtod, not stod: a received NaN is a value of the trace, not an error.
      for (int a = 0; a < task_dim; ++a) row.command.target[a] = std::strtod(fields[4 + a].c_str(), nullptr);
      row.command.send_time = std::stod(fields[4 + 2 * task_dim + 2]);
      row.command.wall_send_ns = std::stoll(fields[4 + 2 * task_dim + 3]);
    } catch (const std::logic_error&) {
      fail("expected numbers");
    }
    if (row.step < 0 || (!rows.empty() && row.step <= rows.back().step)) fail("expected steps >= 0, increasing");
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<ScriptedFrame> read_operator_script(const std::string& file) {
  const std::string refusal = file_refusal(file, kMaxDataFileBytes, "an operator script");
  if (!refusal.empty()) throw std::runtime_error(file + ": " + refusal);
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot read the operator script");
  std::vector<ScriptedFrame> frames;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream row(line);
    ScriptedFrame f;
    if (!(row >> f.t) || !std::isfinite(f.t) || (!frames.empty() && f.t < frames.back().t)) {
      throw std::runtime_error(file + ":" + std::to_string(number) + ": expected 't FRAME', t [s] finite and non-decreasing");
    }
    std::getline(row >> std::ws, f.frame);
    frames.push_back(std::move(f));
  }
  return frames;
}

}  // namespace tasksync
