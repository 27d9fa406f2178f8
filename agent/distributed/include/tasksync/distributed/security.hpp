#pragma once
// DDS Security material as deploy/security/generate.sh lays it out (docs/security.md): which
// files a process uses, checked before Cyclone sees them, so that a bad file is named. Cyclone
// reports a tampered governance and a tampered permissions document alike, without the file.

#include <filesystem>
#include <string>

#include "tasksync/scenario/scenario.hpp"
#include "tasksync/transport/dds_transport.hpp"

namespace tasksync {

/// The material's name for the coordinator's identity (its folder; CN=tasksync-coordinator).
inline constexpr const char* kCoordinatorIdentity = "coordinator";
/// The material's name for agent `id`'s identity (folder agent-<id>; CN=tasksync-agent-<id>).
std::string agent_identity(int id);

/// The files of `identity` under `dir`, each checked: readable; the certificate issued by the
/// identity CA, in its validity period and matching the key; the governance and permissions
/// documents signed by the permissions CA.
/// @throws ConfigError naming the file and what is wrong with it.
transport::DdsSecurity security_files(const std::filesystem::path& dir, const std::string& identity);

/// `options` with the security files of `identity` when the scenario turns DDS Security on
/// (`security.dir`), else unchanged. @throws ConfigError as security_files().
transport::DdsOptions with_security(transport::DdsOptions options, const Scenario& scenario,
                                    const std::string& identity);

/// Checks the files of the coordinator and of every agent of a secured scenario (none when
/// security is off), so that `tasksync run` and `check` stop before any process starts.
/// @throws ConfigError as security_files().
void check_security_material(const Scenario& scenario);

}  // namespace tasksync
