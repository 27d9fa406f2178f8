#include "tasksync/scenario/provenance.hpp"

#include <openssl/evp.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "tasksync/scenario/scenario.hpp"
#include "tasksync/version/build_info.hpp"

namespace tasksync {

std::string sha256_hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &length, EVP_sha256(), nullptr) != 1) {
    throw std::runtime_error("SHA-256: OpenSSL's EVP_Digest failed");
  }
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xf];
  }
  return hex;
}

namespace {

void emit_canonical(YAML::Emitter& out, const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      // Sorted by key through indices: assigning a YAML::Node (as std::sort of nodes would)
      // overwrites the node it refers to, inside the document.
      std::vector<std::string> keys;
      std::vector<YAML::Node> values;
      for (const auto& entry : node) {
        keys.push_back(entry.first.Scalar());
        values.push_back(entry.second);
      }
      std::vector<std::size_t> order(keys.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::sort(order.begin(), order.end(), [&keys](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
      out << YAML::BeginMap;
      for (const std::size_t i : order) {
        out << YAML::Key << keys[i] << YAML::Value;
        emit_canonical(out, values[i]);
      }
      out << YAML::EndMap;
      return;
    }
    case YAML::NodeType::Sequence:
      // Vectors (lists of scalars) on one line, as the shipped scenarios write them.
      if (std::all_of(node.begin(), node.end(), [](const YAML::Node& item) { return item.IsScalar(); })) {
        out << YAML::Flow;
      }
      out << YAML::BeginSeq;
      for (const YAML::Node& item : node) emit_canonical(out, item);
      out << YAML::EndSeq;
      return;
    case YAML::NodeType::Scalar:
      // yaml-cpp tags a quoted scalar "!": keep it a string ("1" stays text, 1 a number).
      if (node.Tag() == "!") out << YAML::DoubleQuoted;
      out << node.Scalar();
      return;
    case YAML::NodeType::Null:
    case YAML::NodeType::Undefined:
      out << YAML::Null;
      return;
  }
}

}  // namespace

std::string canonical_yaml(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetIndent(2);
  emit_canonical(out, node);
  return std::string(out.c_str()) + "\n";
}

std::string derive_run_id(const Scenario& scenario) {
  return sha256_hex(scenario.scenario_sha256 + "\nseed " + std::to_string(scenario.seed) + "\ntasksync " +
                    build_info().version)
      .substr(0, 16);
}

}  // namespace tasksync
