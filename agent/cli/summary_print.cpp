#include "summary_print.hpp"

#include <algorithm>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace tasksync::cli {
namespace {

std::string fixed(const nlohmann::json& value, int digits = 4) {
  if (value.is_null()) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value.get<double>());
  return buffer;
}

/// The entries of an object keyed by agent id in numeric order: the JSON object sorts its keys as
/// strings (1, 10, 11, ..., 2).
std::vector<std::pair<std::string, const nlohmann::json*>> by_agent_id(const nlohmann::json& object) {
  std::vector<std::pair<std::string, const nlohmann::json*>> entries;
  for (const auto& [id, value] : object.items()) entries.emplace_back(id, &value);
  std::sort(entries.begin(), entries.end(),
            [](const auto& a, const auto& b) { return std::stol(a.first) < std::stol(b.first); });
  return entries;
}

}  // namespace

void print_summary(const nlohmann::json& summary, const std::filesystem::path& out) {
  std::printf("scenario %s (%s, law %s, Ks %g): %s in %.2f s wall\n",
              summary["scenario"].get<std::string>().c_str(), summary["mode"].get<std::string>().c_str(),
              summary["sync_law"].get<std::string>().c_str(), summary["Ks"].get<double>(),
              summary["status"].get<std::string>().c_str(), summary["wall_seconds"].get<double>());
  std::printf("  %-6s %4s %14s %18s %12s %12s\n", "agent", "dof", "track_err_end", "track_err_max>10s",
              "detJJt(0)", "detJJt(end)");
  for (const auto& [id, agent] : by_agent_id(summary["agents"])) {
    const nlohmann::json& a = *agent;
    std::printf("  %-6s %4d %14s %18s %12s %12s\n", id.c_str(), a["dof"].get<int>(),
                fixed(a["tracking_error_final"]).c_str(), fixed(a["tracking_error_max_after_10s"]).c_str(),
                fixed(a["det_JJt_initial"]).c_str(), fixed(a["det_JJt_final"]).c_str());
  }
  std::printf("  %-6s %14s %18s %18s\n", "pair", "sync_rms", "sync_rms>5s", "sync_max>10s");
  for (const auto& p : summary["pairs"]) {
    const std::string pair = std::to_string(p["a"].get<int>()) + "-" + std::to_string(p["b"].get<int>());
    std::printf("  %-6s %14s %18s %18s\n", pair.c_str(), fixed(p["sync_error_rms"]).c_str(),
                fixed(p["sync_error_rms_after_5s"]).c_str(), fixed(p["sync_error_max_after_10s"]).c_str());
  }
  std::printf("  sync settle time (all pairs < 1e-2 m): %s s\n", fixed(summary["sync_settle_time"]).c_str());
  std::printf("  %-6s %12s %14s %14s %10s %8s %8s %8s\n", "link", "T_mean [s]", "T^ p50 [s]", "delay p99 [s]",
              "max dT^/dt", "lost", "late", "invalid");
  for (const auto& l : summary["links"]) {
    const std::string link = std::to_string(l["from"].get<int>()) + "->" + std::to_string(l["to"].get<int>());
    std::printf("  %-6s %12s %14s %14s %10s %8ld %8ld %8ld\n", link.c_str(), fixed(l["delay_configured_mean"]).c_str(),
                fixed(l["effective_delay_p50"]).c_str(), fixed(l["delay_measured_p99"]).c_str(),
                fixed(l["effective_delay_rate_max"], 3).c_str(), l["lost"].get<long>(), l["late_dropped"].get<long>(),
                l["invalid"].get<long>());
  }
  if (summary.contains("loop")) {
    for (const auto& [id, entry] : by_agent_id(summary["loop"])) {
      const nlohmann::json& loop = *entry;
      std::printf("  agent %s loop: lateness p50 %.0f us, p99 %.0f us, max %.0f us, %ld deadline misses%s\n", id.c_str(),
                  loop["lateness_p50"].get<double>() * 1e6, loop["lateness_p99"].get<double>() * 1e6,
                  loop["lateness_max"].get<double>() * 1e6, loop["deadline_misses"].get<long>(),
                  loop["sched_fifo"].get<bool>() ? "" : " (no SCHED_FIFO)");
    }
  }
  std::printf("outputs: %s/summary.json, %s/timeseries.csv\n", out.c_str(), out.c_str());
}

}  // namespace tasksync::cli
