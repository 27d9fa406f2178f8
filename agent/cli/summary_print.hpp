#pragma once
// The table `sim` and `run` print from a run's summary.json.

#include <filesystem>
#include <nlohmann/json.hpp>

namespace tasksync::cli {

void print_summary(const nlohmann::json& summary, const std::filesystem::path& out);

}  // namespace tasksync::cli
