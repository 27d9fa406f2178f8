#include "tasksync/campaign/campaign.hpp"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/provenance.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync::campaign {

namespace {

/// Columns every `runs` row has; a varied key or metric may not take one of these names.
const std::set<std::string> kReservedColumns{"run_id", "point", "repeat", "sets", "status",
                                             "error", "wall_seconds", "lambda2"};

/// The seed keys a repeat moves besides the top-level `seed`, when the point's tree has them
/// (docs/campaigns.md#repeats). Absent ones follow the top-level seed already.
const std::vector<std::vector<std::string>> kSeedPaths{{"fleet", "seed"},
                                                      {"topology", "seed"},
                                                      {"topology", "link_defaults", "seed"},
                                                      {"topology", "link_defaults", "spread", "seed"}};
constexpr int kDefaultScenarioSeed = 1;  // Scenario::seed when the file sets none

const std::set<std::string> kAggregates{"min", "max", "mean"};

/// A value as `--set` takes it: a scalar's text, a list or map in flow style; null: "" (unset).
std::string set_value(const YAML::Node& node) {
  if (node.IsNull()) return "";
  if (node.IsScalar()) return node.Scalar();
  YAML::Emitter out;
  out << YAML::Flow << node;
  return out.c_str();
}

std::vector<std::string> list_values(const ConfigNode& list) {
  if (!list.is_sequence() || list.yaml().size() == 0) list.fail("expected a non-empty list of values");
  std::vector<std::string> values;
  for (const ConfigNode& item : list.items()) values.push_back(set_value(item.yaml()));
  return values;
}

ConfigNode child(const ConfigNode& map, const std::string& key) {
  return ConfigNode(map.yaml()[key], map.file(), map.path() + "." + key);
}

void check_key(const ConfigNode& at, const std::string& key) {
  if (key.empty() || key.find('=') != std::string::npos || key.front() == '.' || key.back() == '.' ||
      key.find("..") != std::string::npos) {
    at.fail("expected a --set key path such as fleet.count, got '" + key + "'");
  }
}

Axis single_axis(const ConfigNode& vary, const std::string& key) {
  check_key(vary, key);
  Axis axis{{key}, {}};
  for (const std::string& v : list_values(child(vary, key))) axis.values.push_back({v});
  return axis;
}

/// `zip: [{key: [..], key2: [..]}, ...]`: each group one axis; its lists have one length.
std::vector<Axis> zip_axes(const ConfigNode& zip) {
  if (!zip.is_sequence() || zip.yaml().size() == 0) zip.fail("expected a list of groups {key: [values], ...}");
  std::vector<Axis> axes;
  for (const ConfigNode& group : zip.items()) {
    if (!group.is_map() || group.yaml().size() == 0) group.fail("expected a map of keys to lists of values");
    Axis axis;
    std::string first_key;
    for (const auto& entry : group.yaml()) {
      const std::string key = entry.first.as<std::string>();
      check_key(group, key);
      const std::vector<std::string> values = list_values(child(group, key));
      if (axis.keys.empty()) {
        first_key = key;
        axis.values.resize(values.size());
      } else if (values.size() != axis.values.size()) {
        child(group, key).fail("expected " + std::to_string(axis.values.size()) + " values (as many as " + first_key +
                               "), got " + std::to_string(values.size()));
      }
      axis.keys.push_back(key);
      for (size_t i = 0; i < values.size(); ++i) axis.values[i].push_back(values[i]);
    }
    axes.push_back(std::move(axis));
  }
  return axes;
}

std::vector<Axis> parse_vary(const ConfigNode& vary) {
  if (!vary.is_map()) vary.fail("expected a map of --set keys to lists of values (and zip: groups)");
  std::vector<Axis> axes;
  for (const auto& entry : vary.yaml()) {
    const std::string key = entry.first.as<std::string>();
    if (key == "zip") {
      for (Axis& a : zip_axes(child(vary, key))) axes.push_back(std::move(a));
    } else {
      axes.push_back(single_axis(vary, key));
    }
  }
  std::set<std::string> seen;
  for (const Axis& a : axes) {
    for (const std::string& k : a.keys) {
      if (!seen.insert(k).second) vary.fail("key '" + k + "' is varied twice");
    }
  }
  return axes;
}

/// `name` or `fn(container.field...)`: checked for shape here; a path summary.json lacks gives null.
Metric parse_metric(const ConfigNode& node) {
  const std::string expression = node.text();
  std::string path = expression;
  const size_t open = expression.find('(');
  if (open != std::string::npos) {
    const std::string fn = expression.substr(0, open);
    if (!kAggregates.count(fn) || expression.back() != ')') {
      node.fail("expected a dotted summary.json path or min(...), max(...), mean(...) of one, got '" + expression + "'");
    }
    path = expression.substr(open + 1, expression.size() - open - 2);
    if (path.find('.') == std::string::npos) {
      node.fail("expected " + fn + "(CONTAINER.FIELD), e.g. max(pairs.sync_error_rms_after_5s), got '" + expression + "'");
    }
  }
  check_key(node, path);
  return {expression, column_name(expression)};
}

/// The tree a point's scenario resolves to before its seeds: the file, `extends`, the varied sets.
YAML::Node point_tree(const Campaign& c, const std::vector<std::string>& sets) {
  YAML::Node root = ConfigNode::load_with_extends(c.scenario.string());
  for (const std::string& s : sets) apply_override(root, s);
  return root;
}

/// The seed entries of repeat r > 0: every seed the tree has, plus r (docs/campaigns.md#repeats).
/// @throws ConfigError naming `file` and the seed when one is no integer: yaml-cpp's conversion
/// threw an exception of its own, which named nothing.
std::vector<std::string> repeat_seed_sets(const YAML::Node& tree, int r, const std::string& file) {
  if (r == 0) return {};
  const auto integer = [&](const YAML::Node& node, const std::string& key, long& value) {
    if (!node || !node.IsScalar()) return false;
    if (!YAML::convert<long>::decode(node, value)) {
      throw ConfigError(file + ": repeat: the scenario's " + key + " '" + node.Scalar() +
                        "' is not an integer, so the repeats cannot move it");
    }
    return true;
  };
  const YAML::Node top = tree.IsMap() ? tree["seed"] : YAML::Node();
  long base = kDefaultScenarioSeed;
  integer(top, "seed", base);
  std::vector<std::string> sets{"seed=" + std::to_string(base + r)};
  for (const std::vector<std::string>& path : kSeedPaths) {
    YAML::Node node = YAML::Clone(tree);
    std::string key;
    for (const std::string& segment : path) {
      node = node.IsMap() ? node[segment] : YAML::Node();
      if (!node) break;
      key += (key.empty() ? "" : ".") + segment;
    }
    if (long seed = 0; integer(node, key, seed)) sets.push_back(key + "=" + std::to_string(seed + r));
  }
  return sets;
}

std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ConfigError(file.string() + ": cannot read the file");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

const char* to_string(Mode mode) { return mode == Mode::kSim ? "sim" : "run"; }

std::string column_name(const std::string& text) {
  std::string out;
  for (const char ch : text) out += std::isalnum(static_cast<unsigned char>(ch)) ? ch : '_';
  while (!out.empty() && out.back() == '_') out.pop_back();  // "max(a.b)" -> max_a_b
  return out;
}

std::vector<std::string> Campaign::varied_keys() const {
  std::vector<std::string> keys;
  for (const Axis& a : axes) keys.insert(keys.end(), a.keys.begin(), a.keys.end());
  return keys;
}

Campaign load_campaign(const std::filesystem::path& file) {
  Campaign c;
  c.file = file;
  c.text = read_text(file);
  const ConfigNode root(ConfigNode::load_file(file.string()), file.string(), "");
  root.expect_keys({"scenario", "vary", "repeat", "mode", "metrics"});
  const ConfigNode scenario = root["scenario"];
  c.scenario = std::filesystem::absolute(file.parent_path() / scenario.text()).lexically_normal();
  if (!std::filesystem::is_regular_file(c.scenario)) scenario.fail("no scenario file " + c.scenario.string());
  if (auto mode = root.find("mode")) {
    const std::string m = mode->text();
    if (m != "sim" && m != "run") mode->fail("expected sim or run, got '" + m + "'");
    c.mode = m == "sim" ? Mode::kSim : Mode::kRun;
  }
  if (auto repeat = root.find("repeat")) {
    c.repeat = repeat->integer();
    if (c.repeat < 1) repeat->fail("expected an integer >= 1, got " + std::to_string(c.repeat));
  }
  if (auto vary = root.find("vary")) c.axes = parse_vary(*vary);
  const ConfigNode metrics = root["metrics"];
  if (!metrics.is_sequence() || metrics.yaml().size() == 0) metrics.fail("expected a non-empty list of metrics");
  for (const ConfigNode& m : metrics.items()) c.metrics.push_back(parse_metric(m));

  std::set<std::string> columns = kReservedColumns;
  for (const std::string& key : c.varied_keys()) {
    if (!columns.insert(column_name(key)).second) {
      root["vary"].fail("key '" + key + "' gives the column '" + column_name(key) + "', which another column has");
    }
  }
  for (size_t i = 0; i < c.metrics.size(); ++i) {
    if (!columns.insert(c.metrics[i].column).second) {
      metrics.items()[i].fail("gives the column '" + c.metrics[i].column + "', which another column has");
    }
  }
  return c;
}

std::string invalid_point_run_id(const std::filesystem::path& scenario, const std::vector<std::string>& sets) {
  std::string text = scenario.string();
  for (const std::string& s : sets) text += "\n" + s;
  return sha256_hex(text + "\n" + build_info().version).substr(0, 16);
}

std::uint64_t point_count(const Campaign& c) {
  std::uint64_t count = static_cast<std::uint64_t>(c.repeat);
  std::string product;  // "4 x 9 x 2 values x 3 repeats"
  bool overflow = false;
  for (const Axis& a : c.axes) {
    product += std::to_string(a.values.size()) + (&a == &c.axes.back() ? " values x " : " x ");
    overflow = overflow || __builtin_mul_overflow(count, static_cast<std::uint64_t>(a.values.size()), &count);
  }
  product += std::to_string(c.repeat) + (c.repeat == 1 ? " repeat" : " repeats");
  if (overflow || count > kMaxPoints) {
    throw ConfigError(c.file.string() + (c.axes.empty() ? ": repeat: " : ": vary: ") + (overflow ? "at least 2^64" : std::to_string(count)) +
                      " points (" + product + "), and a campaign has at most " + std::to_string(kMaxPoints) +
                      " (kMaxPoints): expected fewer values or repeats, or several campaigns");
  }
  return count;
}

std::vector<Point> expand_points(const Campaign& c) {
  const size_t combinations = point_count(c) / static_cast<std::uint64_t>(c.repeat);
  std::vector<size_t> sizes;
  for (const Axis& a : c.axes) sizes.push_back(a.values.size());
  std::vector<Point> points;
  std::map<std::string, int> index_of_id;
  for (size_t combination = 0; combination < combinations; ++combination) {
    // Mixed radix, the last axis fastest.
    std::vector<size_t> digit(c.axes.size());
    for (size_t rest = combination, a = c.axes.size(); a-- > 0;) {
      digit[a] = rest % sizes[a];
      rest /= sizes[a];
    }
    Point base;
    for (size_t a = 0; a < c.axes.size(); ++a) {
      for (size_t k = 0; k < c.axes[a].keys.size(); ++k) {
        const std::string& value = c.axes[a].values[digit[a]][k];
        base.varied.emplace_back(c.axes[a].keys[k], value);
        if (!value.empty()) base.sets.push_back(c.axes[a].keys[k] + "=" + value);
      }
    }
    std::optional<YAML::Node> tree;
    try {
      tree = point_tree(c, base.sets);
    } catch (const ConfigError&) {
      // The point fails when run, with this message; its seeds cannot be read.
    }
    for (int r = 0; r < c.repeat; ++r) {
      Point p = base;
      p.index = static_cast<int>(points.size());
      p.repeat = r;
      if (tree) {
        for (std::string& s : repeat_seed_sets(*tree, r, c.file.string())) p.sets.push_back(std::move(s));
      }
      try {
        p.run_id = derive_run_id(load_scenario(c.scenario.string(), p.sets));
      } catch (const ConfigError&) {
        p.run_id = invalid_point_run_id(c.scenario, p.sets);
      }
      const auto [it, fresh] = index_of_id.emplace(p.run_id, p.index);
      if (!fresh) {
        throw ConfigError(c.file.string() + ": vary: points " + std::to_string(it->second) + " and " +
                          std::to_string(p.index) + " resolve to the same scenario (run id " + p.run_id +
                          "): a varied value that changes nothing?");
      }
      points.push_back(std::move(p));
    }
  }
  return points;
}

nlohmann::json evaluate_metric(const Metric& metric, const nlohmann::json& summary) {
  const auto walk = [](const nlohmann::json& from, const std::string& path) -> nlohmann::json {
    const nlohmann::json* node = &from;
    std::stringstream segments(path);
    for (std::string segment; std::getline(segments, segment, '.');) {
      if (node->is_object() && node->contains(segment)) {
        node = &(*node)[segment];
      } else if (node->is_array() && !segment.empty() && std::all_of(segment.begin(), segment.end(), ::isdigit) &&
                 std::stoul(segment) < node->size()) {
        node = &(*node)[std::stoul(segment)];
      } else {
        return nullptr;
      }
    }
    return node->is_number() || node->is_string() || node->is_boolean() ? *node : nlohmann::json(nullptr);
  };
  const size_t open = metric.expression.find('(');
  if (open == std::string::npos) return walk(summary, metric.expression);
  const std::string fn = metric.expression.substr(0, open);
  const std::string inner = metric.expression.substr(open + 1, metric.expression.size() - open - 2);
  const size_t dot = inner.find('.');
  const std::string container = inner.substr(0, dot), field = inner.substr(dot + 1);
  if (!summary.contains(container)) return nullptr;
  // Members without a number (a null: no data) are left out; none at all gives null.
  double result = 0.0;
  long count = 0;
  for (const nlohmann::json& member : summary[container]) {
    const nlohmann::json value = walk(member, field);
    if (!value.is_number()) continue;
    const double v = value.get<double>();
    if (fn == "mean") result += v;
    else if (count == 0) result = v;
    else result = fn == "max" ? std::max(result, v) : std::min(result, v);
    ++count;
  }
  if (count == 0) return nullptr;
  return fn == "mean" ? result / count : result;
}

}  // namespace tasksync::campaign
