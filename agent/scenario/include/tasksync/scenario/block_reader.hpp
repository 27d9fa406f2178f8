#pragma once
// One reader for every plain-data block of a scenario. A block declares its keys once, beside its
// fields, in a free function template of its own header (the layer that owns the type knows
// nothing of YAML):
//
//   template <class Keys> void describe(Keys& k, JitterModel& j) {
//     k.required("kind", j.kind, {{"uniform", JitterModel::Kind::kUniform}, ...});
//     k.optional("shape", j.shape);
//   }
//
// Keys offers required(key, field), optional(key, field), required_if(condition, key, field) (the
// condition may read fields declared before it), the same with an enum's names, block(key, fn)
// (or optional_block) for a sub-block whose keys fill fields of this one, and custom(key) for a key whose forms are
// read by hand (a number-or-list gain, a tagged plant). Field types: double, bool, int,
// std::uint64_t (>= 0), std::string, VecX, std::vector of numbers or of blocks, std::optional of a
// block, and any type with a describe of its own.
//
// read_block walks that list twice: once to refuse keys it does not name (ConfigNode::expect_keys,
// in declaration order), once to read each key into its field by the field's type. Range rules
// are the owning type's (netem::LinkModel, netem::check(JitterBufferOptions), FailurePolicy::check,
// ...); their FieldError (netem/field_error.hpp) names the field, and label_field_error puts the file and the
// field's full path on it. docs/scenarios.md#adding-a-key says how to add a key.

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "tasksync/netem/field_error.hpp"
#include "tasksync/plant/types.hpp"
#include "tasksync/scenario/config_node.hpp"

namespace tasksync {

/// An enum read by name: the names, in the order the error message lists them.
template <typename Enum>
using EnumNames = std::initializer_list<std::pair<const char*, Enum>>;

template <typename T>
T read_block(const ConfigNode& node);
template <typename T>
void read_block_into(const ConfigNode& node, T& value);

namespace block_detail {

template <typename T>
struct IsVector : std::false_type {};
template <typename T>
struct IsVector<std::vector<T>> : std::true_type {};
template <typename T>
struct IsNumberVector : std::false_type {};
template <typename T>
struct IsNumberVector<std::vector<T>> : std::is_arithmetic<T> {};

template <typename T>
struct IsOptional : std::false_type {};
template <typename T>
struct IsOptional<std::optional<T>> : std::true_type {};

/// Collects the declared keys.
struct KeyList {
  std::vector<const char*> keys;
  template <typename T>
  void required(const char* key, T&) { keys.push_back(key); }
  template <typename T>
  void optional(const char* key, T&) { keys.push_back(key); }
  template <typename T>
  void required_if(bool, const char* key, T&) { keys.push_back(key); }
  template <typename Enum>
  void required(const char* key, Enum&, EnumNames<Enum>) { keys.push_back(key); }
  template <typename Enum>
  void optional(const char* key, Enum&, EnumNames<Enum>) { keys.push_back(key); }
  template <typename Fn>
  void block(const char* key, Fn&&) { keys.push_back(key); }
  template <typename Fn>
  void optional_block(const char* key, Fn&&) { keys.push_back(key); }
  void custom(const char* key) { keys.push_back(key); }
};

template <typename Enum>
Enum by_name(const ConfigNode& node, EnumNames<Enum> names) {
  const std::string text = node.text();
  std::string expected;
  std::size_t i = 0;
  for (const auto& [name, value] : names) {
    if (text == name) return value;
    expected += std::string(i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + name;
    ++i;
  }
  node.fail("expected " + expected + ", got '" + text + "'");
}

template <typename T>
void read_value(const ConfigNode& node, T& field) {
  if constexpr (std::is_same_v<T, double>) {
    field = node.number();
  } else if constexpr (std::is_same_v<T, bool>) {
    field = node.boolean();
  } else if constexpr (std::is_same_v<T, int>) {
    field = node.integer();
  } else if constexpr (std::is_same_v<T, std::uint64_t>) {
    const int value = node.integer();
    if (value < 0) node.fail("expected an integer >= 0");
    field = static_cast<std::uint64_t>(value);
  } else if constexpr (std::is_same_v<T, std::string>) {
    field = node.text();
  } else if constexpr (std::is_same_v<T, VecX>) {
    const std::vector<double> values = node.numbers();
    if (values.size() > static_cast<std::size_t>(kMaxTaskDim)) {
      node.fail("expected at most " + std::to_string(kMaxTaskDim) + " numbers (one per task axis)");
    }
    field = Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
  } else if constexpr (IsNumberVector<T>::value) {
    field.clear();
    for (const ConfigNode& item : node.items()) {
      typename T::value_type value = 0;
      read_value(item, value);
      field.push_back(value);
    }
  } else if constexpr (IsVector<T>::value) {
    field.clear();
    for (const ConfigNode& item : node.items()) field.push_back(read_block<typename T::value_type>(item));
  } else if constexpr (IsOptional<T>::value) {
    field.emplace();
    read_block_into(node, *field);
  } else {
    read_block_into(node, field);
  }
}

/// Reads each declared key that the block sets into its field.
struct KeyReader {
  const ConfigNode& node;
  template <typename T>
  void required(const char* key, T& field) { read_value(node[key], field); }
  template <typename T>
  void optional(const char* key, T& field) {
    if (auto child = node.find(key)) read_value(*child, field);
  }
  template <typename T>
  void required_if(bool condition, const char* key, T& field) {
    if (condition) required(key, field);
    else optional(key, field);
  }
  template <typename Fn>
  void block(const char* key, Fn&& fn) { read_sub_block(node[key], fn); }
  template <typename Fn>
  void optional_block(const char* key, Fn&& fn) {
    if (auto child = node.find(key)) read_sub_block(*child, fn);
  }
  template <typename Fn>
  static void read_sub_block(const ConfigNode& child, Fn& fn) {
    KeyList list;
    fn(list);
    child.expect_keys(list.keys);
    KeyReader reader{child};
    fn(reader);
  }
  void custom(const char*) {}
  template <typename Enum>
  void required(const char* key, Enum& field, EnumNames<Enum> names) { field = by_name(node[key], names); }
  template <typename Enum>
  void optional(const char* key, Enum& field, EnumNames<Enum> names) {
    if (auto child = node.find(key)) field = by_name(*child, names);
  }
};

}  // namespace block_detail

/// The keys a describe function declares, in order: `declare(keys)` is called once.
template <typename Declare>
std::vector<const char*> keys_of(Declare&& declare) {
  block_detail::KeyList list;
  declare(list);
  return list.keys;
}

/// The keys `describe` declares for T, in order.
template <typename T>
std::vector<const char*> declared_keys() {
  T value = T();  // value-initialized: DelayModel's default constructor is explicit
  return keys_of([&](auto& keys) { describe(keys, value); });
}

/// Reads into `value` (its defaults stand for absent optional keys). @throws ConfigError naming
/// the file and the field: an unknown key, a missing required one, a value of the wrong type.
template <typename T>
void read_block_into(const ConfigNode& node, T& value) {
  node.expect_keys(declared_keys<T>());
  block_detail::KeyReader reader{node};
  describe(reader, value);
}

template <typename T>
T read_block(const ConfigNode& node) {
  T value = T();
  read_block_into(node, value);
  return value;
}

/// One value of a field type (as a key of a block is read).
template <typename T>
T value_of(const ConfigNode& node) {
  T value = T();
  block_detail::read_value(node, value);
  return value;
}

/// Runs `check` (an owner's range rules); a FieldError it throws becomes a ConfigError at
/// `node`'s path, then `prefix`, then the field's.
template <typename Check>
void label_field_error(const ConfigNode& node, Check&& check, const std::string& prefix = "") {
  try {
    check();
  } catch (const FieldError& e) {
    node.fail_at(prefix + e.field(), e.what());
  }
}

}  // namespace tasksync
