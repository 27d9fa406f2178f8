#include "tasksync/scenario/config_node.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace tasksync {

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

namespace {

/// Counts the nodes of `node` with aliases expanded, giving up past `budget`: the walk costs at
/// most the budget however the aliases nest.
bool within_node_budget(const YAML::Node& node, long& budget) {
  if (--budget < 0) return false;
  if (node.IsSequence() || node.IsMap()) {
    for (const auto& entry : node) {
      if (node.IsMap() ? !within_node_budget(entry.first, budget) || !within_node_budget(entry.second, budget)
                       : !within_node_budget(entry, budget)) {
        return false;
      }
    }
  }
  return true;
}

/// The path of the first mapping key that is not a scalar (`{[]: 1}`), "" if none: every reader
/// names a field by its key's text, and yaml-cpp's conversion of such a key threw an exception of
/// its own that named neither the file nor the field. Walks what within_node_budget has bounded.
std::string non_scalar_key(const YAML::Node& node, const std::string& path) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      if (!entry.first.IsScalar()) return path.empty() ? "(top level)" : path;
      const std::string at = path.empty() ? entry.first.Scalar() : path + "." + entry.first.Scalar();
      if (std::string found = non_scalar_key(entry.second, at); !found.empty()) return found;
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      if (std::string found = non_scalar_key(node[i], path + "[" + std::to_string(i) + "]"); !found.empty()) return found;
    }
  }
  return "";
}

/// Whether `text` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, at most
/// U+10FFFF).
bool valid_utf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const std::size_t n = text.size();
  for (std::size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    std::size_t length = 0;
    std::uint32_t code = 0, least = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xe0) == 0xc0) {
      length = 2, code = c & 0x1f, least = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
      length = 3, code = c & 0x0f, least = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
      length = 4, code = c & 0x07, least = 0x10000;
    } else {
      return false;
    }
    if (i + length > n) return false;
    for (std::size_t k = 1; k < length; ++k) {
      if ((s[i + k] & 0xc0) != 0x80) return false;
      code = (code << 6) | (s[i + k] & 0x3f);
    }
    if (code < least || code > 0x10ffff || (code >= 0xd800 && code <= 0xdfff)) return false;
    i += length;
  }
  return true;
}

}  // namespace

std::string file_refusal(const std::string& file, std::uintmax_t max_bytes, const std::string& what) {
  std::error_code error;
  const std::filesystem::file_status status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) return "cannot read the file";
  if (!std::filesystem::is_regular_file(status)) return "cannot read the file: not a regular file";
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (error) return "cannot read the file";
  if (bytes > max_bytes) {
    return std::to_string(bytes) + " bytes, more than the " + std::to_string(max_bytes) + " " + what + " may have";
  }
  return "";
}

YAML::Node ConfigNode::load_file(const std::string& file) {
  const std::string refusal = file_refusal(file, kMaxConfigFileBytes, "a configuration file");
  if (!refusal.empty()) throw ConfigError(file + ": " + refusal);
  std::vector<YAML::Node> documents;
  try {
    std::ifstream in(file);
    if (!in) throw ConfigError(file + ": cannot read the file");
    documents = YAML::LoadAll(in);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(file + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": malformed YAML: " + e.msg);
  }
  if (documents.size() > 1) throw ConfigError(file + ": expected one YAML document, got " + std::to_string(documents.size()));
  YAML::Node root = documents.empty() ? YAML::Node() : documents.front();
  long budget = kMaxConfigNodes;
  if (!within_node_budget(root, budget)) {
    throw ConfigError(file + ": more than " + std::to_string(kMaxConfigNodes) +
                      " YAML nodes once its aliases are expanded, the most a configuration file may have");
  }
  if (const std::string at = non_scalar_key(root, ""); !at.empty()) {
    throw ConfigError(file + ": " + at + ": expected text keys, got a list or a mapping as a key");
  }
  return root;
}

namespace {

/// A non-empty list whose items are all maps with an `id` (an empty list replaces, so that
/// `agents: []` drops a base's agents).
bool is_list_of_identified_maps(const YAML::Node& node) {
  if (!node.IsSequence() || node.size() == 0) return false;
  for (const YAML::Node& item : node) {
    if (!item.IsMap() || !item["id"]) return false;
  }
  return true;
}

}  // namespace

YAML::Node merge_yaml(const YAML::Node& base, const YAML::Node& over) {
  if (base.IsMap() && over.IsMap()) {
    YAML::Node out = YAML::Clone(base);
    for (const auto& entry : over) {
      const std::string key = entry.first.as<std::string>();
      out[key] = out[key] ? merge_yaml(out[key], entry.second) : YAML::Clone(entry.second);
    }
    return out;
  }
  if (is_list_of_identified_maps(base) && is_list_of_identified_maps(over)) {
    YAML::Node out = YAML::Clone(base);
    for (const YAML::Node& item : over) {
      bool found = false;
      for (std::size_t i = 0; i < out.size() && !found; ++i) {
        if (out[i]["id"].Scalar() == item["id"].Scalar()) {
          out[i] = merge_yaml(out[i], item);
          found = true;
        }
      }
      if (!found) out.push_back(YAML::Clone(item));
    }
    return out;
  }
  return YAML::Clone(over);
}

YAML::Node ConfigNode::load_with_extends(const std::string& file) {
  YAML::Node node = load_file(file);
  std::vector<std::string> chain{file};
  while (node.IsMap() && node["extends"]) {
    const YAML::Node extends = node["extends"];
    if (!extends.IsScalar()) throw ConfigError(chain.back() + ": extends: expected a file name");
    const std::string base_file =
        (std::filesystem::path(chain.back()).parent_path() / extends.Scalar()).string();
    if (chain.size() > 16) throw ConfigError(file + ": extends: chain longer than 16 files (a cycle?)");
    node.remove("extends");
    node = merge_yaml(load_file(base_file), node);
    chain.push_back(base_file);
  }
  return node;
}

void ConfigNode::fail(const std::string& expected) const {
  throw ConfigError(file_ + ": " + (path_.empty() ? "(top level)" : path_) + ": " + expected);
}

bool ConfigNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key] && !node_[key].IsNull();  // `key: ~` means absent
}

std::optional<ConfigNode> ConfigNode::find(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a mapping of keys to values");
  const YAML::Node child = node_[key];
  if (!child || child.IsNull()) return std::nullopt;
  return ConfigNode(child, file_, path_.empty() ? key : path_ + "." + key);
}

ConfigNode ConfigNode::operator[](const std::string& key) const {
  auto child = find(key);
  if (!child) fail("missing required key '" + key + "'");
  return *child;
}

std::vector<ConfigNode> ConfigNode::items() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<ConfigNode> out;
  for (size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

double ConfigNode::number() const {
  double value = 0.0;
  if (!node_.IsScalar() || !YAML::convert<double>::decode(node_, value) || !std::isfinite(value)) {
    fail("expected a finite number, got '" + (node_.IsScalar() ? node_.Scalar() : std::string("a ") +
         (node_.IsSequence() ? "list" : "mapping")) + "'");
  }
  return value;
}

double ConfigNode::positive_number() const {
  const double value = number();
  if (!(value > 0.0)) fail("expected a positive number, got " + node_.Scalar());
  return value;
}

int ConfigNode::integer() const {
  int value = 0;
  if (!node_.IsScalar() || !YAML::convert<int>::decode(node_, value)) {
    fail("expected an integer, got '" + (node_.IsScalar() ? node_.Scalar() : std::string("non-scalar")) + "'");
  }
  return value;
}

bool ConfigNode::boolean() const {
  bool value = false;
  if (!node_.IsScalar() || !YAML::convert<bool>::decode(node_, value)) fail("expected true or false");
  return value;
}

std::string ConfigNode::text() const {
  if (!node_.IsScalar()) fail("expected a text value");
  if (!valid_utf8(node_.Scalar())) fail("expected UTF-8 text");
  return node_.Scalar();
}

std::vector<double> ConfigNode::numbers(int expected, const std::string& what) const {
  if (!node_.IsSequence()) fail("expected a list of numbers");
  if (expected >= 0 && static_cast<int>(node_.size()) != expected) {
    fail("expected " + std::to_string(expected) + " numbers" + (what.empty() ? "" : " (" + what + ")") +
         ", got " + std::to_string(node_.size()));
  }
  if (expected < 0 && node_.size() == 0) fail("expected a non-empty list of numbers");
  std::vector<double> out;
  for (const ConfigNode& item : items()) out.push_back(item.number());
  return out;
}

void ConfigNode::fail_at(const std::string& relative, const std::string& expected) const {
  const std::string path = relative.empty() ? path_ : path_.empty() ? relative : path_ + "." + relative;
  ConfigNode(node_, file_, path).fail(expected);
}

void ConfigNode::expect_keys(std::initializer_list<const char*> allowed) const {
  expect_keys(std::vector<const char*>(allowed));
}

void ConfigNode::expect_keys(const std::vector<const char*>& allowed) const {
  if (!node_.IsMap()) fail("expected a mapping of keys to values");
  for (const auto& entry : node_) {
    const std::string key = entry.first.as<std::string>();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw ConfigError(file_ + ": " + (path_.empty() ? "" : path_ + ".") + key +
                        ": unknown key (expected one of: " + list + ")");
    }
  }
}

namespace {

std::size_t list_index(const std::string& key, const std::string& part, std::size_t size) {
  std::size_t index = 0;
  try {
    index = std::stoul(part);
  } catch (const std::exception&) {
    throw ConfigError("--set " + key + ": '" + part + "' must be a list index");
  }
  if (index >= size) throw ConfigError("--set " + key + ": list index " + part + " out of range");
  return index;
}

void assign_at_path(YAML::Node& root, const std::string& key, const std::vector<std::string>& parts,
                    const YAML::Node& value) {
  if (!root.IsMap()) throw ConfigError("--set " + key + ": the scenario is not a mapping");
  // Walk with fresh handles (YAML::Node assignment would alias, not descend).
  YAML::Node at = root;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node next = at.IsSequence() ? at[list_index(key, parts[i], at.size())] : at[parts[i]];
    at.reset(next);
  }
  if (at.IsSequence()) {
    at[list_index(key, parts.back(), at.size())] = value;
  } else {
    at[parts.back()] = value;
  }
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw ConfigError("--set " + assignment + ": expected key.path=value");
  }
  const std::string key = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": the value is not valid YAML: " + e.msg);
  }
  long budget = kMaxConfigNodes;
  if (!within_node_budget(value, budget)) {
    throw ConfigError("--set " + key + ": more than " + std::to_string(kMaxConfigNodes) +
                      " YAML nodes once its aliases are expanded");
  }
  if (!non_scalar_key(value, "").empty()) {
    throw ConfigError("--set " + key + ": expected text keys in the value, got a list or a mapping as a key");
  }
  std::vector<std::string> parts;
  std::stringstream stream(key);
  for (std::string part; std::getline(stream, part, '.');) {
    if (part.empty()) throw ConfigError("--set " + key + ": empty path segment");
    parts.push_back(part);
  }
  try {
    assign_at_path(root, key, parts, value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set " + key + ": the path does not fit the scenario: " + e.msg);
  }
}

}  // namespace tasksync
