// Writes the scenario fuzz target's libFuzzer dictionary (docs/reliability.md, "Hostile input"):
//
//   tasksync_scenario_dict FILE [SCENARIO...]
//
// Every key the scenario library declares, found by walking the `describe` functions
// (block_reader.hpp) from the blocks a scenario is read into, into each field's own type and
// sub-block, with the names of each enum; then every key of the given YAML files (the shipped
// scenarios), for the blocks scenario.cpp reads by hand (agents, plants, the trajectory, the
// topology). run_fuzzer.sh writes it into the fuzz build before each run, so it cannot fall
// behind the reader.

#include <yaml-cpp/yaml.h>

#include <cstdio>
#include <fstream>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tasksync/scenario/block_reader.hpp"
#include "tasksync/scenario/scenario.hpp"

namespace tasksync {
namespace {

template <typename T>
struct Element {
  using type = T;
};
template <typename T>
struct Element<std::vector<T>> {
  using type = T;
};
template <typename T>
struct Element<std::optional<T>> {
  using type = T;
};

/// A Keys (block_reader.hpp) that collects every key and enum name, descending into fields
/// whose type has a describe of its own.
struct AllKeys {
  std::set<std::string>& tokens;

  template <typename T>
  void field(const char* key) {
    tokens.insert(key);
    using Inner = typename Element<T>::type;
    if constexpr (requires(AllKeys& k, Inner& v) { describe(k, v); }) {
      Inner value = Inner();
      describe(*this, value);
    }
  }
  template <typename T>
  void required(const char* key, T&) { field<T>(key); }
  template <typename T>
  void optional(const char* key, T&) { field<T>(key); }
  template <typename T>
  void required_if(bool, const char* key, T&) { field<T>(key); }
  template <typename Enum>
  void required(const char* key, Enum&, EnumNames<Enum> names) { named(key, names); }
  template <typename Enum>
  void optional(const char* key, Enum&, EnumNames<Enum> names) { named(key, names); }
  template <typename Fn>
  void block(const char* key, Fn&& fn) {
    tokens.insert(key);
    fn(*this);
  }
  template <typename Fn>
  void optional_block(const char* key, Fn&& fn) { block(key, fn); }
  void custom(const char* key) { tokens.insert(key); }

  template <typename Enum>
  void named(const char* key, EnumNames<Enum> names) {
    tokens.insert(key);
    for (const auto& [name, value] : names) tokens.insert(name);
  }
};

template <typename T>
void collect(std::set<std::string>& tokens) {
  AllKeys keys{tokens};
  T value = T();
  describe(keys, value);
}

void yaml_keys(const YAML::Node& node, std::set<std::string>& tokens) {
  if (node.IsMap()) {
    for (const auto& entry : node) {
      if (entry.first.IsScalar()) tokens.insert(entry.first.Scalar());
      yaml_keys(entry.second, tokens);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) yaml_keys(item, tokens);
  }
}

}  // namespace
}  // namespace tasksync

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: tasksync_scenario_dict FILE [SCENARIO...]\n");
    return 2;
  }
  std::set<std::string> tokens;
  // The blocks read into whole: the scenario, a link entry, the operator; the rest hang off them.
  tasksync::collect<tasksync::Scenario>(tokens);
  tasksync::collect<tasksync::LinkSpec>(tokens);
  tasksync::collect<tasksync::OperatorSpec>(tokens);
  const std::size_t declared = tokens.size();
  for (int i = 2; i < argc; ++i) tasksync::yaml_keys(YAML::LoadFile(argv[i]), tokens);
  std::ofstream out(argv[1]);
  out << "# Written by tasksync_scenario_dict (tests/fuzz/scenario_dict.cpp): the scenario library's\n"
         "# declared keys and enum names, then the shipped files' keys.\n";
  for (const std::string& token : tokens) {
    std::string escaped;
    for (const char c : token) escaped += c == '"' || c == '\\' ? std::string("\\") + c : std::string(1, c);
    out << "\"" << escaped << "\"\n";
  }
  std::printf("tasksync_scenario_dict: %zu tokens (%zu declared) in %s\n", tokens.size(), declared, argv[1]);
  return out ? 0 : 1;
}
