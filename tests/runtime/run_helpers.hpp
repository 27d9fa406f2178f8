#pragma once
// Helpers for tests that load scenarios, run them and read their outputs back.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "tasksync/runtime/simulator.hpp"

namespace tasksync::test {

inline std::string scenario_path(const std::string& name) {
  return std::string(TASKSYNC_SCENARIO_DIR) + "/" + name;
}

/// A fresh directory under the system temp dir, removed at destruction.
class TempDir {
 public:
  TempDir() {
    std::string pattern = (std::filesystem::temp_directory_path() / "tasksync-test-XXXXXX").string();
    path_ = mkdtemp(pattern.data());
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  /// Writes `text` to a file in this directory and returns its path.
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return (path_ / name).string();
  }

 private:
  std::filesystem::path path_;
};

inline nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

/// timeseries.csv as columns by header name; empty cells read as NaN.
struct Csv {
  std::vector<std::string> header;
  std::map<std::string, std::vector<double>> columns;
  size_t rows() const { return columns.empty() ? 0 : columns.begin()->second.size(); }
};

inline Csv read_csv(const std::filesystem::path& file) {
  Csv csv;
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  std::stringstream head(line);
  for (std::string cell; std::getline(head, cell, ',');) csv.header.push_back(cell);
  while (std::getline(in, line)) {
    std::stringstream row(line);
    std::string cell;
    for (const std::string& name : csv.header) {
      if (!std::getline(row, cell, ',')) cell.clear();
      csv.columns[name].push_back(cell.empty() ? std::nan("") : std::stod(cell));
    }
  }
  return csv;
}

struct CommandResult {
  int status;
  std::string output;  ///< stdout and stderr together
};

/// Runs a shell command; `output` is what it wrote to stdout.
inline CommandResult run_command(const std::string& command) {
  FILE* pipe = popen(command.c_str(), "r");
  CommandResult result{-1, ""};
  if (!pipe) return result;
  char buffer[4096];
  while (size_t n = fread(buffer, 1, sizeof buffer, pipe)) result.output.append(buffer, n);
  const int raw = pclose(pipe);
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  return result;
}

/// Runs the tasksync binary with `args` (shell-quoted by the caller); stdout and stderr together.
inline CommandResult run_tasksync(const std::string& args) {
  return run_command(std::string(TASKSYNC_BIN) + " " + args + " 2>&1");
}

inline std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Every file and folder below `dir` (itself included) by path relative to it: a file's bytes,
/// a folder as "/". Equal listings are byte-identical trees; a missing `dir` lists as empty.
inline std::map<std::string, std::string> tree_listing(const std::filesystem::path& dir) {
  std::map<std::string, std::string> tree;
  if (!std::filesystem::exists(dir)) return tree;
  tree["."] = "/";
  for (const auto& entry : std::filesystem::recursive_directory_iterator(dir)) {
    tree[std::filesystem::relative(entry.path(), dir).string()] = entry.is_directory() ? "/" : read_file(entry.path());
  }
  return tree;
}

/// `sim` runs of shipped scenarios with their outputs read back, by name: a test suite runs them
/// once in its SetUpTestSuite and its tests read them.
class SimRuns {
 public:
  struct Run {
    nlohmann::json summary;
    Csv csv;
  };
  /// Runs `sim` on the shipped scenario `file` with `overrides`, under `name`; a failed run fails
  /// the calling test.
  void add(const std::string& name, const std::string& file, const std::vector<std::string>& overrides = {}) {
    const Scenario s = load_scenario(scenario_path(file), overrides);
    const auto out = dir_.path() / name;
    const SimulationResult result = run_simulation(s, out);
    if (!result.ok) ADD_FAILURE() << name << ": " << result.error;
    runs_[name] = {result.summary, read_csv(out / "timeseries.csv")};
  }
  const Run& operator[](const std::string& name) const { return runs_.at(name); }

 private:
  TempDir dir_;
  std::map<std::string, Run> runs_;
};

}  // namespace tasksync::test
