#include "tasksync/runtime/timeseries_writer.hpp"

#include <stdexcept>

namespace tasksync {

TimeseriesWriter::TimeseriesWriter(const std::string& path, int task_dim, int max_dof, int max_params)
    : file_(std::fopen(path.c_str(), "w")), path_(path), m_(task_dim), n_(max_dof), p_(max_params) {
  if (!file_) throw std::runtime_error(path + ": cannot create the file");
  std::string header = "t,agent";
  auto columns = [&header](const char* prefix, int count) {
    for (int k = 0; k < count; ++k) header += "," + std::string(prefix) + std::to_string(k);
  };
  columns("x", m_);
  columns("xd", m_);
  columns("q", n_);
  header += ",tracking_error,det_jjt";
  columns("r", m_);
  columns("jt_tau", n_);
  columns("theta_hat", p_);
  std::fprintf(file_, "%s\n", header.c_str());
}

TimeseriesWriter::~TimeseriesWriter() {
  if (file_) std::fclose(file_);
}

template <typename Vec>
void TimeseriesWriter::write_padded(const Vec& v, int width) {
  for (int k = 0; k < width; ++k) {
    if (k < v.size()) std::fprintf(file_, ",%.9g", v[k]); else std::fputs(",", file_);
  }
}

void TimeseriesWriter::write(const TimeseriesRow& row) {
  std::fprintf(file_, "%.6f,%d", row.t, row.agent);
  write_padded(row.x, m_);
  write_padded(row.xd, m_);
  write_padded(row.q, n_);
  std::fprintf(file_, ",%.9g,%.9g", (row.x - row.xd).norm(), row.det_jjt);
  write_padded(row.r, m_);
  write_padded(row.jt_tau, n_);
  write_padded(row.theta_hat, p_);
  std::fputc('\n', file_);
}

void TimeseriesWriter::close() {
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace tasksync
