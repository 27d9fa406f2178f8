#pragma once
// Which scenario produced an output: the resolved scenario in a canonical text form, its SHA-256,
// and the run id of a run that the resolved scenario determines (docs/provenance.md).

#include <yaml-cpp/yaml.h>

#include <string>
#include <string_view>

namespace tasksync {

struct Scenario;

/// Lower-case hex SHA-256 of `bytes`.
std::string sha256_hex(std::string_view bytes);

/// The canonical text of a YAML document: mappings with their keys sorted, block style (lists of
/// scalars on one line), scalars as written (quoted where they were quoted). Two documents with the same content in another key
/// order or layout give the same text, and loading the text gives the same canonical text again.
std::string canonical_yaml(const YAML::Node& node);

/// 16 hex digits of SHA-256 over the resolved scenario's hash, its seed and the tasksync version:
/// the id of a run that the resolved scenario determines bit for bit (`sim`, `run --clock
/// virtual`, a campaign's points).
std::string derive_run_id(const Scenario& scenario);

}  // namespace tasksync
