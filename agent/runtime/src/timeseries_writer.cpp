#include "tasksync/runtime/timeseries_writer.hpp"

#include <array>
#include <cassert>
#include <charconv>
#include <stdexcept>

namespace tasksync {
namespace {

// Rows are formatted with std::to_chars into one line buffer and written with one fwrite:
// printf's "%.9g" dominated the writer's cost. to_chars with a precision is specified to give
// printf's output (C locale), so the file is byte for byte what "%.6f" / "%.9g" gave.

/// Room for ",%.9g": comma, sign, 9 digits, point, "e-308" (17 characters at most).
constexpr std::size_t kGeneralChars = 24;
/// Room for "%.6f" of any double up to DBL_MAX: sign, 309 digits, point, 6 decimals.
constexpr std::size_t kFixedChars = 320;
/// Room for ",%d".
constexpr std::size_t kIntChars = 12;
/// Longest row: t, agent, then 3m + 2n + p + 2 fields of ",%.9g", and the newline.
constexpr std::size_t kMaxRowChars =
    kFixedChars + kIntChars + (3 * kMaxTaskDim + 2 * kMaxDof + kMaxParams + 2) * kGeneralChars + 1;

char* put_general(char* out, double value) {  // ",%.9g"
  *out++ = ',';
  return std::to_chars(out, out + kGeneralChars - 1, value, std::chars_format::general, 9).ptr;
}

template <typename Vec>
char* put_padded(char* out, const Vec& v, int width) {  // entries an agent lacks stay empty
  for (int k = 0; k < width; ++k) {
    if (k < v.size()) out = put_general(out, v[k]); else *out++ = ',';
  }
  return out;
}

}  // namespace

TimeseriesWriter::TimeseriesWriter(const std::string& path, int task_dim, int max_dof, int max_params)
    : file_(std::fopen(path.c_str(), "w")), path_(path), m_(task_dim), n_(max_dof), p_(max_params) {
  if (!file_) throw std::runtime_error(path + ": cannot create the file");
  assert(m_ <= kMaxTaskDim && n_ <= kMaxDof && p_ <= kMaxParams);  // a row fits kMaxRowChars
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

void TimeseriesWriter::write(const TimeseriesRow& row) {
  std::array<char, kMaxRowChars> line;
  char* out = line.data();
  out = std::to_chars(out, out + kFixedChars, row.t, std::chars_format::fixed, 6).ptr;
  *out++ = ',';
  out = std::to_chars(out, out + kIntChars - 1, row.agent).ptr;
  out = put_padded(out, row.x, m_);
  out = put_padded(out, row.xd, m_);
  out = put_padded(out, row.q, n_);
  out = put_general(out, (row.x - row.xd).norm());
  out = put_general(out, row.det_jjt);
  out = put_padded(out, row.r, m_);
  out = put_padded(out, row.jt_tau, n_);
  out = put_padded(out, row.theta_hat, p_);
  *out++ = '\n';
  std::fwrite(line.data(), 1, static_cast<std::size_t>(out - line.data()), file_);
}

void TimeseriesWriter::close() {
  const bool failed = std::ferror(file_) != 0;
  const bool close_failed = std::fclose(file_) != 0;
  file_ = nullptr;
  if (failed || close_failed) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace tasksync
