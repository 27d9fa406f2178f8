#pragma once
// Strict reading of YAML configuration: every error names the file, the field and what was
// expected (exit status 2 at the CLI); unknown keys are errors, so typos never pass silently.

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace tasksync {

/// Bad input: a configuration file, a field or a command-line value.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// The most bytes a configuration file may have: the largest shipped scenario has 5 kB, a
/// generated fleet needs no more than its templates, and a file of junk is refused before it is
/// parsed.
inline constexpr std::uintmax_t kMaxConfigFileBytes = 1 << 20;
/// The most YAML nodes a file may have, counted with every alias expanded as the loader reads
/// them: a few hundred bytes of nested aliases would otherwise expand to gigabytes.
inline constexpr long kMaxConfigNodes = 200000;

/// The most bytes a file a scenario names for its data may have: a delay trace, an operator
/// trace (operator.csv) or an operator script. 16 MiB holds a delay trace of 1.5 million points
/// (a quarter of an hour at 1 kHz) in about 50 MB once read.
inline constexpr std::uintmax_t kMaxDataFileBytes = 16 << 20;

/// Why a file a scenario reads may not be read, or "" if it may: it must be a regular file (a
/// device such as /dev/zero, or a FIFO, would be read for ever) of at most `max_bytes` bytes;
/// `what` names the limit ("a configuration file").
std::string file_refusal(const std::string& file, std::uintmax_t max_bytes, const std::string& what);

/// A YAML node with its location, for messages "FILE: FIELD: expected ...".
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string file, std::string path);

  /// Parses a file. @throws ConfigError if unreadable, not a regular file, larger than kMaxConfigFileBytes, malformed
  /// (with line and column), more than one YAML document, or more than kMaxConfigNodes nodes
  /// once its aliases are expanded.
  static YAML::Node load_file(const std::string& file);
  /// Parses a file and resolves `extends: BASE` (a path relative to the file, chains allowed):
  /// the file's keys are merged over the base's. Maps merge key by key; lists of maps that all
  /// carry an `id` merge item by id; any other value replaces the base's.
  static YAML::Node load_with_extends(const std::string& file);

  const std::string& path() const { return path_; }
  const std::string& file() const { return file_; }
  const YAML::Node& yaml() const { return node_; }
  bool has(const std::string& key) const;
  /// Required child; @throws ConfigError "missing" when absent.
  ConfigNode operator[](const std::string& key) const;
  std::optional<ConfigNode> find(const std::string& key) const;
  /// Sequence items; @throws ConfigError when not a sequence.
  std::vector<ConfigNode> items() const;
  bool is_sequence() const { return node_.IsSequence(); }
  bool is_map() const { return node_.IsMap(); }

  double number() const;          ///< finite number
  double positive_number() const; ///< finite and > 0
  int integer() const;
  bool boolean() const;
  std::string text() const;  ///< a scalar, valid UTF-8
  /// Sequence of finite numbers; @param expected size, or -1 for any non-empty size.
  std::vector<double> numbers(int expected = -1, const std::string& what = "") const;

  /// @throws ConfigError naming the first key of this map not in `allowed`.
  void expect_keys(std::initializer_list<const char*> allowed) const;
  void expect_keys(const std::vector<const char*>& allowed) const;
  [[noreturn]] void fail(const std::string& expected) const;
  /// Fails at a field below this node: `relative` is its path from here ("jitter.correlation").
  [[noreturn]] void fail_at(const std::string& relative, const std::string& expected) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

/// `over` merged over `base`, as `extends` merges (maps key by key, lists of maps with an `id` item
/// by id, anything else replaced); neither argument is modified.
YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over);

/// Applies one `--set key.path=value` override to a YAML tree; the value is parsed as YAML
/// (`sync.Ks=0`, `agents.0.q0=[0.1, 0.2]`). Sequence items are addressed by 0-based index.
/// @throws ConfigError on malformed overrides or paths through missing sequence items.
void apply_override(YAML::Node& root, const std::string& assignment);

}  // namespace tasksync
