#include "tasksync/campaign/plan.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <sstream>

#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/provenance.hpp"
#include "tasksync/scenario/scenario.hpp"
#include "tasksync/runtime/simulator.hpp"

extern char** environ;

namespace tasksync::campaign {

namespace {

nlohmann::ordered_json point_json(const Point& p) {
  nlohmann::ordered_json varied = nlohmann::ordered_json::object();
  for (const auto& [key, value] : p.varied) varied[key] = value;
  return {{"index", p.index}, {"run_id", p.run_id}, {"sets", p.sets}, {"varied", varied}, {"repeat", p.repeat}};
}

Point point_from_json(const nlohmann::ordered_json& j) {
  Point p;
  p.index = j.at("index").get<int>();
  p.run_id = j.at("run_id").get<std::string>();
  p.sets = j.at("sets").get<std::vector<std::string>>();
  for (const auto& [key, value] : j.at("varied").items()) p.varied.emplace_back(key, value.get<std::string>());
  p.repeat = j.at("repeat").get<int>();
  return p;
}

/// `tasksync run SCENARIO --set ... --clock virtual` into the point's directory; its exit status.
int spawn_run(const std::string& self_exe, const Plan& plan, const Point& p, const std::filesystem::path& out) {
  std::vector<std::string> argv{self_exe, "run", plan.scenario.string(), "--clock", "virtual",
                                "--out", out.string(), "--run-id", p.run_id};
  for (const std::string& s : p.sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  std::vector<char*> args;
  for (std::string& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, self_exe.c_str(), nullptr, nullptr, args.data(), environ) != 0) return -1;
  int raw = 0;
  while (waitpid(pid, &raw, 0) < 0 && errno == EINTR) {
  }
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : 128 + WTERMSIG(raw);
}

nlohmann::json read_json(const std::filesystem::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

}  // namespace

const Point* Plan::find(const std::string& run_id) const {
  for (const Point& p : points) {
    if (p.run_id == run_id) return &p;
  }
  return nullptr;
}

Plan make_plan(const Campaign& c, std::vector<Point> points) {
  return {c.file.string(), c.text, sha256_hex(c.text), c.scenario, c.mode, c.varied_keys(), c.metrics, std::move(points)};
}

std::filesystem::path plan_file(const std::filesystem::path& dir) { return dir / "plan.json"; }
std::filesystem::path run_dir(const std::filesystem::path& dir, const std::string& run_id) {
  return dir / "runs" / run_id;
}
std::filesystem::path point_file(const std::filesystem::path& dir, const std::string& run_id) {
  return run_dir(dir, run_id) / "point.json";
}

void check_same_campaign(const std::filesystem::path& where, const std::string& held_file,
                         const std::string& held_sha256, const Plan& plan) {
  if (held_sha256 == plan.campaign_sha256) return;
  // The names may be equal (the file was edited since): the hashes say what differs.
  throw ConfigError(where.string() + ": holds the campaign " + held_file + " with contents of sha256 " +
                    held_sha256.substr(0, 12) + ", and " + plan.campaign_file + " now has sha256 " +
                    plan.campaign_sha256.substr(0, 12) +
                    ": a campaign directory belongs to one campaign file's contents, compared by sha256, not "
                    "by path; expected another --out directory, or the file as it was (campaign_text in " +
                    where.string() + ")");
}

void write_atomically(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(tmp.string() + ": cannot write");
  }
  std::filesystem::rename(tmp, file);
}

void write_plan(const std::filesystem::path& dir, const Plan& plan) {
  nlohmann::ordered_json metrics = nlohmann::ordered_json::array(), points = nlohmann::ordered_json::array();
  for (const Metric& m : plan.metrics) metrics.push_back({{"expression", m.expression}, {"column", m.column}});
  for (const Point& p : plan.points) points.push_back(point_json(p));
  const nlohmann::ordered_json j = {{"campaign_file", plan.campaign_file},
                                    {"campaign_sha256", plan.campaign_sha256},
                                    {"campaign_text", plan.campaign_text},
                                    {"scenario", plan.scenario.string()},
                                    {"mode", to_string(plan.mode)},
                                    {"varied_keys", plan.varied_keys},
                                    {"metrics", metrics},
                                    {"points", points}};
  write_atomically(plan_file(dir), j.dump(2) + "\n");
}

Plan read_plan(const std::filesystem::path& dir) {
  const std::filesystem::path file = plan_file(dir);
  std::ifstream in(file);
  if (!in) throw ConfigError(file.string() + ": cannot read the file (not a campaign directory?)");
  try {
    const nlohmann::ordered_json j = nlohmann::ordered_json::parse(in);
    Plan plan;
    plan.campaign_file = j.at("campaign_file").get<std::string>();
    plan.campaign_sha256 = j.at("campaign_sha256").get<std::string>();
    plan.campaign_text = j.at("campaign_text").get<std::string>();
    plan.scenario = j.at("scenario").get<std::string>();
    plan.mode = j.at("mode").get<std::string>() == "run" ? Mode::kRun : Mode::kSim;
    plan.varied_keys = j.at("varied_keys").get<std::vector<std::string>>();
    for (const auto& m : j.at("metrics")) {
      plan.metrics.push_back({m.at("expression").get<std::string>(), m.at("column").get<std::string>()});
    }
    for (const auto& p : j.at("points")) plan.points.push_back(point_from_json(p));
    return plan;
  } catch (const nlohmann::json::exception& e) {
    throw ConfigError(file.string() + ": malformed plan: " + e.what());
  }
}

void run_point(const std::filesystem::path& dir, const std::string& run_id, const std::string& self_exe) {
  const Plan plan = read_plan(dir);
  const Point* point = plan.find(run_id);
  if (!point) throw ConfigError(plan_file(dir).string() + ": points: no point with run id " + run_id);
  const std::filesystem::path out = run_dir(dir, run_id);
  std::filesystem::create_directories(out);
  std::filesystem::remove(point_file(dir, run_id));  // a rerun: absent until this one has finished
  const auto start = std::chrono::steady_clock::now();

  nlohmann::ordered_json result = {{"run_id", run_id}, {"status", "failed"}, {"error", nullptr},
                                   {"wall_seconds", 0.0}, {"lambda2", nullptr}};
  nlohmann::json summary;
  try {
    const Scenario s = load_scenario(plan.scenario.string(), point->sets);
    write_atomically(out / "scenario.yaml", s.resolved_yaml);
    result["lambda2"] = s.graph().algebraic_connectivity();
    if (plan.mode == Mode::kSim) {
      const SimulationResult sim = run_simulation(s, out, {}, run_id);
      summary = sim.summary;
      if (!sim.ok) result["error"] = sim.error;
    } else {
      const int status = spawn_run(self_exe, plan, *point, out);
      if (std::filesystem::exists(out / "summary.json")) summary = read_json(out / "summary.json");
      if (status != 0 && !summary.contains("error")) {
        result["error"] = "tasksync run exited with status " + std::to_string(status) + " (" + (out / "point.log").string() + ")";
      } else if (summary.contains("error")) {
        result["error"] = summary["error"];
      }
    }
    if (summary.value("status", "") == "ok" && result["error"].is_null()) result["status"] = "ok";
  } catch (const std::exception& e) {  // ConfigError: `check` refuses this point
    result["error"] = e.what();
  }
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (const Metric& m : plan.metrics) metrics[m.column] = evaluate_metric(m, summary);
  result["metrics"] = metrics;
  result["wall_seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_atomically(point_file(dir, run_id), result.dump(2) + "\n");
}

}  // namespace tasksync::campaign
