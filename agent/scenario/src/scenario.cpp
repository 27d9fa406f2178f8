#include "tasksync/scenario/scenario.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <map>
#include <set>

#include "tasksync/scenario/block_reader.hpp"
#include "tasksync/scenario/config_node.hpp"
#include "tasksync/scenario/provenance.hpp"
#include "tasksync/scenario/scenario_expansion.hpp"

namespace tasksync {
namespace {

/// A diagonal gain: one number for every entry, or a list of exactly `size`.
template <typename Vec>
Vec diagonal_gain(const ConfigNode& node, int size, const std::string& what) {
  Vec out(size);
  if (node.is_sequence()) {
    const std::vector<double> values = node.numbers(size, what);
    for (int i = 0; i < size; ++i) out[i] = values[i];
  } else {
    out.setConstant(node.number());
  }
  for (int i = 0; i < size; ++i) {
    if (!(out[i] > 0.0)) node.fail("expected positive gains, got " + std::to_string(out[i]));
  }
  return out;
}

VecQ joint_vector(const ConfigNode& node, int n) {
  const std::vector<double> values = node.numbers(n, "one per joint");
  VecQ out(n);
  for (int i = 0; i < n; ++i) out[i] = values[i];
  return out;
}

/// Where an agent's controller keys come from: its own `controller` block, then the scenario's.
struct ControllerBlocks {
  std::optional<ConfigNode> own;
  std::optional<ConfigNode> shared;
};

/// The keys a `controller` block may set, the scenario-wide one or an agent's own.
void expect_controller_keys(const ConfigNode& controller) {
  controller.expect_keys({"Kt", "Lambda", "KJ", "gamma_inv", "theta_hat0", "theta_hat0_scale"});
}

/// The agent's own controller key if set, else the scenario-wide one; one of them must set it.
ConfigNode required_controller_key(const ConfigNode& agent, const ControllerBlocks& blocks, const char* key) {
  if (blocks.own) {
    if (auto value = blocks.own->find(key)) return *value;
  }
  if (blocks.shared) {
    if (auto value = blocks.shared->find(key)) return *value;
  }
  agent.fail(std::string("missing controller key '") + key + "' (here or in controller)");
}

/// Most points obstacle avoidance adds between two neighbouring chain points (hostile input).
constexpr int kMaxLinkPoints = 16;

/// joint_limits: a planar arm's range from the scenario (only what the sub-task keeps away from:
/// its joints have no stop), any other arm's from its model (a URDF's <limit>s).
void parse_joint_limits(const ConfigNode& node, const PlantSpec& plant, const ArmModel& model, Subtask& s) {
  const int n = model.dof();
  if (plant.type != PlantSpec::Type::kPlanarArm) {
    for (const char* key : {"lower", "upper"}) {
      if (node.has(key)) node[key].fail("only for a planar arm: a " + plant.type_name() + "'s range is its own joint limits");
    }
    const JointLimits limits = model.joint_limits();
    s.lower.assign(limits.lower.data(), limits.lower.data() + n);
    s.upper.assign(limits.upper.data(), limits.upper.data() + n);
    bool bounded = false;
    for (int i = 0; i < n; ++i) bounded = bounded || std::isfinite(s.upper[i] - s.lower[i]);
    if (!bounded) node["type"].fail("joint_limits needs a joint with a finite range; every joint of the " + plant.type_name() + " is unbounded");
    return;
  }
  s.lower = node["lower"].numbers(n, "one per joint [rad]");
  s.upper = node["upper"].numbers(n, "one per joint [rad]");
  for (int i = 0; i < n; ++i) {
    if (!(s.lower[i] < s.upper[i])) {
      node["upper"].items()[i].fail("expected upper > lower for joint " + std::to_string(i + 1) + ", got " +
                                    std::to_string(s.lower[i]) + " .. " + std::to_string(s.upper[i]));
    }
  }
}

/// obstacle_avoidance: 0 < clearance < influence, link points, and obstacles sized to the task frame.
void check_obstacle_avoidance(const ConfigNode& node, int task_dim, Subtask& s) {
  if (!(s.clearance > 0.0)) node["clearance"].fail("expected a clearance > 0 [m]");
  if (!(s.influence > s.clearance)) {
    node["influence"].fail("expected an influence distance > the clearance (" + std::to_string(s.clearance) + " m)");
  }
  if (s.link_points < 0 || s.link_points > kMaxLinkPoints) {
    node["link_points"].fail("expected 0 to " + std::to_string(kMaxLinkPoints) + " points between neighbouring joints");
  }
  if (s.obstacles.empty()) node["obstacles"].fail("expected at least one obstacle");
  const std::string axes = std::to_string(task_dim);
  for (size_t i = 0; i < s.obstacles.size(); ++i) {
    const ConfigNode item = node["obstacles"].items()[i];
    Obstacle& o = s.obstacles[i];
    const bool sphere = o.shape == Obstacle::Shape::kSphere;
    const std::vector<const char*> other = sphere ? std::vector<const char*>{"point", "normal"}
                                                  : std::vector<const char*>{"centre", "radius"};
    for (const char* key : other) {
      if (item.has(key)) item[key].fail(std::string("only for a ") + (sphere ? "plane" : "sphere"));
    }
    const std::vector<std::pair<const char*, const VecX*>> coordinates =
        sphere ? std::vector<std::pair<const char*, const VecX*>>{{"centre", &o.centre}}
               : std::vector<std::pair<const char*, const VecX*>>{{"point", &o.point}, {"normal", &o.normal}};
    for (const auto& [key, v] : coordinates) {
      if (v->size() != task_dim) item[key].fail("expected " + axes + " numbers, the task frame's axes");
    }
    if (sphere && !(o.radius > 0.0)) item["radius"].fail("expected a radius > 0 [m]");
    if (!sphere) {
      if (!(o.normal.norm() > 0.0)) item["normal"].fail("expected a non-zero normal");
      o.normal.normalize();
    }
  }
}

/// `subtask`: one term (a map, the form of the first scenarios) or a list of at most kMaxSubtasks.
/// A term ignores the keys of other types, as the map form always has: an `extends` that changes
/// a term's type keeps the base's keys (agents merge key by key).
std::vector<Subtask> parse_subtasks(const ConfigNode& node, const PlantSpec& plant, const ArmModel& model) {
  const int n = model.dof();
  const std::vector<ConfigNode> entries = node.is_sequence() ? node.items() : std::vector<ConfigNode>{node};
  if (entries.size() > static_cast<size_t>(kMaxSubtasks)) {
    node.fail("expected at most " + std::to_string(kMaxSubtasks) + " sub-tasks (kMaxSubtasks), got " +
              std::to_string(entries.size()));
  }
  std::vector<Subtask> subtasks;
  for (const ConfigNode& entry : entries) {
    if (!entry.is_map()) entry.fail("expected a sub-task: a map with a type");
    if (auto obstacles = entry.find("obstacles"); obstacles && obstacles->is_sequence() &&
                                                  obstacles->items().size() > static_cast<size_t>(kMaxObstacles)) {
      obstacles->fail("expected at most " + std::to_string(kMaxObstacles) + " obstacles (kMaxObstacles), got " +
                      std::to_string(obstacles->items().size()));
    }
    Subtask s = read_block<Subtask>(entry);
    if (s.kind != Subtask::Kind::kNone) s.gain = entry["gain"].positive_number();
    switch (s.kind) {
      case Subtask::Kind::kJointCentering: {
        const std::vector<ConfigNode> joints = entry["joints"].items();
        for (size_t k = 0; k < joints.size(); ++k) {
          if (s.joints[k] < 1 || s.joints[k] > n) joints[k].fail("expected a joint number from 1 to " + std::to_string(n));
          --s.joints[k];  // 0-based from here on
        }
        s.targets = entry["targets"].numbers(static_cast<int>(s.joints.size()), "one per listed joint");
        break;
      }
      case Subtask::Kind::kJointLimits:
        parse_joint_limits(entry, plant, model, s);
        break;
      case Subtask::Kind::kObstacleAvoidance:
        check_obstacle_avoidance(entry, model.task_dim(), s);
        break;
      case Subtask::Kind::kNone:
      case Subtask::Kind::kManipulability:
        break;
    }
    subtasks.push_back(std::move(s));
  }
  return subtasks;
}

/// A per-joint value: one number for every joint, or a list of exactly n; each >= 0.
VecQ per_joint(const ConfigNode& node, int n) {
  VecQ out(n);
  if (node.is_sequence()) {
    const std::vector<double> values = node.numbers(n, "one per joint");
    for (int i = 0; i < n; ++i) out[i] = values[i];
  } else {
    out.setConstant(node.number());
  }
  if (!(out.array() >= 0.0).all()) node.fail("expected values >= 0");
  return out;
}

DeviceEffects parse_device(const ConfigNode& node, int n) {
  node.expect_keys({"torque_limit", "viscous_friction", "coulomb_friction", "coulomb_velocity",
                    "encoder_resolution", "velocity_cutoff_hz"});
  DeviceEffects device;
  if (auto limit = node.find("torque_limit")) {
    device.torque_limit = per_joint(*limit, n);
    if (!(device.torque_limit.array() > 0.0).all()) limit->fail("expected torque limits > 0");
  }
  if (auto b = node.find("viscous_friction")) device.friction.viscous = per_joint(*b, n);
  if (auto f = node.find("coulomb_friction")) device.friction.coulomb = per_joint(*f, n);
  if (auto w = node.find("coulomb_velocity")) device.friction.coulomb_velocity = w->positive_number();
  if (auto res = node.find("encoder_resolution")) {
    device.encoder_resolution = res->number();
    if (device.encoder_resolution < 0.0) res->fail("expected a resolution >= 0 [rad]");
  }
  if (auto fc = node.find("velocity_cutoff_hz")) {
    device.velocity_cutoff_hz = fc->number();
    if (device.velocity_cutoff_hz < 0.0) fc->fail("expected a cut-off >= 0 [Hz]");
  }
  return device;
}

/// `regressor: planar_lumped` needs a chain that is a planar arm in the root x-y plane, with the
/// planar task and gravity along -y (PlanarArmRegressor::parameters_from_chain).
void check_planar_lumped(const ConfigNode& plant, const ConfigNode& regressor, const std::string& urdf_path,
                         const PlantSpec& spec) {
  if (spec.task != UrdfTask::kPlanar) regressor.fail("planar_lumped needs task: planar");
  const Eigen::Vector3d& g = spec.urdf.chain.gravity;
  if (g.x() != 0.0 || g.z() != 0.0) {
    plant.find("gravity").value_or(regressor).fail("planar_lumped needs gravity [0, -g, 0] (in the arm's plane, along y)");
  }
  try {
    PlanarArmRegressor::parameters_from_chain(spec.urdf.chain);
  } catch (const std::invalid_argument& e) {
    regressor.fail("planar_lumped needs a planar arm; " + urdf_path + ": " + e.what());
  }
}

/// A URDF arm: the file (relative to the scenario), the chain's root and tip links, the task,
/// gravity in the root frame and the regressor. The URDF's own errors name the file and the element.
void parse_urdf_plant(const ConfigNode& plant, PlantSpec& spec) {
  spec.type = PlantSpec::Type::kUrdf;
  if (plant.has("links")) plant["links"].fail("no links for a urdf plant: they come from its file");
  const std::string task = plant["task"].text();
  if (task == "planar") {
    spec.task = UrdfTask::kPlanar;
  } else if (task != "position") {
    plant["task"].fail("expected position or planar, got '" + task + "'");
  }
  Eigen::Vector3d gravity(0.0, 0.0, -9.81);
  if (auto g = plant.find("gravity")) {
    const std::vector<double> values = g->numbers(3, "[gx, gy, gz] in the root frame [m/s^2]");
    gravity = Eigen::Vector3d(values[0], values[1], values[2]);
  }
  const ConfigNode file = plant["file"];
  const std::string path = (std::filesystem::path(plant.file()).parent_path() / file.text()).string();
  try {
    spec.urdf = load_urdf_chain(path, plant["root"].text(), plant["tip"].text(), gravity);
  } catch (const std::invalid_argument& e) {
    file.fail(std::string("a URDF serial chain; ") + e.what());
  }
  if (auto regressor = plant.find("regressor")) {
    const std::string name = regressor->text();
    if (name == "planar_lumped") {
      spec.urdf_regressor = PlantSpec::UrdfRegressor::kPlanarLumped;
      check_planar_lumped(plant, *regressor, path, spec);
    } else if (name != "serial_chain") {
      regressor->fail("expected serial_chain or planar_lumped, got '" + name + "'");
    }
  }
}

PlantSpec parse_plant(const ConfigNode& plant) {
  plant.expect_keys({"type", "gravity", "links", "device", "file", "root", "tip", "task", "regressor"});
  if (plant["type"].text() != "urdf") {
    for (const char* key : {"file", "root", "tip", "task", "regressor"}) {
      if (plant.has(key)) plant[key].fail("only for a urdf plant");
    }
  }
  PlantSpec spec;
  const std::string type = plant["type"].text();
  if (type == "planar_arm") {
    if (auto g = plant.find("gravity")) spec.gravity = g->number();
    for (const ConfigNode& link : plant["links"].items()) {
      link.expect_keys({"length", "mass", "inertia"});
      spec.links.push_back({link["length"].positive_number(), link["mass"].positive_number(),
                            link["inertia"].positive_number()});
    }
    if (spec.links.empty() || spec.links.size() > static_cast<size_t>(kMaxDof)) {
      plant["links"].fail("expected 1 to " + std::to_string(kMaxDof) + " links");
    }
  } else if (type == "phantom_omni") {
    spec.type = PlantSpec::Type::kPhantomOmni;
    if (plant.has("links")) {
      plant["links"].fail("no links for a phantom_omni: its geometry is fixed in OmniParameters");
    }
    if (auto g = plant.find("gravity")) spec.omni.gravity = g->number();
  } else if (type == "urdf") {
    parse_urdf_plant(plant, spec);
  } else {
    plant["type"].fail("expected planar_arm, phantom_omni or urdf, got '" + type + "'");
  }
  if (auto device = plant.find("device")) spec.device = parse_device(*device, spec.dof());
  return spec;
}

/// Gamma^-1: one number per entry of Theta, or one for the inertial and one for the gravity entries.
VecP parse_gamma_inv(const ConfigNode& gamma, const Regressor& regressor) {
  const int p = regressor.parameter_count();
  if (!gamma.is_map()) return diagonal_gain<VecP>(gamma, p, "one per entry of Theta");
  gamma.expect_keys({"inertial", "gravity"});
  const double inertial = gamma["inertial"].positive_number();
  const double gravity = gamma["gravity"].positive_number();
  VecP gamma_inv(p);
  for (int k = 0; k < p; ++k) {
    gamma_inv[k] = regressor.parameter_kind(k) == ParameterKind::kInertial ? inertial : gravity;
  }
  return gamma_inv;
}

/// K_t (size n), Lambda and K_J (size m) and Gamma^-1 (size p); the caller adds the sub-task.
ControllerGains parse_gains(const ConfigNode& agent, const ControllerBlocks& blocks, const ArmModel& model,
                            const Regressor& regressor) {
  const int n = model.dof(), task_dim = model.task_dim();
  const auto key = [&](const char* name) { return required_controller_key(agent, blocks, name); };
  ControllerGains gains;
  gains.kt = diagonal_gain<VecQ>(key("Kt"), n, "one per joint");
  gains.lambda = diagonal_gain<VecX>(key("Lambda"), task_dim, "one per task axis");
  gains.kj = diagonal_gain<VecX>(key("KJ"), task_dim, "one per task axis");
  gains.gamma_inv = parse_gamma_inv(key("gamma_inv"), regressor);
  return gains;
}

/// Theta_hat(0): a list of p numbers, or a scale of the plant's true parameters.
VecP parse_theta_hat0(const ConfigNode& agent, const ControllerBlocks& blocks, const VecP& theta_true, int p) {
  // Theta_hat(0) comes whole from the agent's own controller if it sets either form.
  const bool own_theta = blocks.own && (blocks.own->has("theta_hat0") || blocks.own->has("theta_hat0_scale"));
  const std::optional<ConfigNode>& theta_source = own_theta ? blocks.own : blocks.shared;
  const auto theta_list = theta_source ? theta_source->find("theta_hat0") : std::nullopt;
  const auto theta_scale = theta_source ? theta_source->find("theta_hat0_scale") : std::nullopt;
  if (theta_list && theta_scale) theta_list->fail("set theta_hat0 or theta_hat0_scale, not both");
  if (theta_list) {
    const std::vector<double> values = theta_list->numbers(p, "one per entry of Theta");
    return Eigen::Map<const Eigen::VectorXd>(values.data(), p);
  }
  if (theta_scale) return theta_scale->number() * theta_true;
  agent.fail("missing controller key 'theta_hat0' or 'theta_hat0_scale'");
}

/// q0 and qdot0, with q0 inside the joint ranges.
void parse_initial_state(const ConfigNode& node, const ArmModel& model, AgentSpec& agent) {
  const int n = model.dof();
  agent.q0 = joint_vector(node["q0"], n);
  agent.qdot0 = node.has("qdot0") ? joint_vector(node["qdot0"], n) : VecQ::Zero(n);
  if (!model.joint_limits().contains(agent.q0)) {
    node["q0"].fail("expected joint angles inside the " + agent.plant.type_name() + "'s joint ranges");
  }
}

/// The joint loop's damping -K_t s, with u held over the control step dt, is stable per joint
/// only while dt K_t / M_jj < 2 (the explicit-discretization limit; FACTS.md, docs/robots.md).
/// Checked at q0: a joint beyond it there diverges within steps, as a light wrist does with the
/// Table I gains. Along the run M(q) changes; UrdfFleet tests the shipped fleet's margin over it.
void check_hold_margin(const ConfigNode& kt, const ArmModel& model, const AgentSpec& agent, double dt) {
  const MatQQ m = model.mass_matrix(agent.q0);
  for (int j = 0; j < model.dof(); ++j) {
    const double ratio = dt * agent.gains.kt[j] / m(j, j);
    if (!(ratio < 2.0)) {
      std::ostringstream why;
      why << "joint " << j + 1 << ": dt K_t / M_jj(q0) = " << ratio << " >= 2 (dt = " << dt << " s, K_t = "
          << agent.gains.kt[j] << ", M_jj(q0) = " << m(j, j)
          << "): held over a control step, the joint's damping -K_t s is unstable; expected K_t < 2 M_jj(q0) / dt = "
          << 2.0 * m(j, j) / dt << " there";
      kt.fail(why.str());
    }
  }
}

AgentSpec parse_agent(const ConfigNode& node, const std::optional<ConfigNode>& shared_controller, double dt) {
  node.expect_keys({"id", "plant", "q0", "qdot0", "subtask", "controller"});
  AgentSpec agent;
  agent.id = node["id"].integer();
  if (agent.id < 1) node["id"].fail("expected a positive integer");

  agent.plant = parse_plant(node["plant"]);
  const std::unique_ptr<ArmModel> model = make_model(agent.plant);
  const std::unique_ptr<Regressor> regressor = make_regressor(agent.plant);
  const int n = model->dof(), task_dim = model->task_dim();
  if (n < task_dim) {
    (agent.plant.type == PlantSpec::Type::kUrdf ? node["plant"] : node["plant"]["links"])
        .fail("expected at least as many joints as task dimensions");
  }
  parse_initial_state(node, *model, agent);

  const ControllerBlocks blocks{node.find("controller"), shared_controller};
  if (blocks.own) expect_controller_keys(*blocks.own);
  agent.gains = parse_gains(node, blocks, *model, *regressor);
  check_hold_margin(required_controller_key(node, blocks, "Kt"), *model, agent, dt);
  agent.theta_hat0 = parse_theta_hat0(node, blocks, true_parameters(agent.plant), regressor->parameter_count());

  if (node.has("subtask")) agent.gains.subtasks = parse_subtasks(node["subtask"], agent.plant, *model);
  for (const Subtask& s : agent.gains.subtasks) {
    if (s.kind != Subtask::Kind::kNone && n == task_dim) {
      node["subtask"].fail("a sub-task needs a redundant arm (more joints than task dimensions)");
    }
  }
  const MatXQ j = model->jacobian(agent.q0);
  if (!((j * j.transpose()).determinant() > kMinDetJJt)) {
    node["q0"].fail("the arm is singular at q0 (det(J J^T) ~ 0): the task-space law is undefined there");
  }
  return agent;
}

/// Synchronization compares every X_i with its neighbours' (eq. 17, 25), so all agents need one
/// task space. Checked on the plants alone, before gains sized by it are read.
void check_one_task_space(const std::vector<ConfigNode>& agents) {
  std::optional<std::pair<int, PlantSpec>> first;
  int first_dim = 0;
  for (const ConfigNode& a : agents) {
    const PlantSpec plant = parse_plant(a["plant"]);
    const int m = make_model(plant)->task_dim();
    if (!first) {
      first.emplace(a["id"].integer(), plant);
      first_dim = m;
    } else if (m != first_dim) {
      a.fail("one task space for every agent: agent " + std::to_string(first->first) + " (" +
             first->second.type_name() + ") moves in " + std::to_string(first_dim) + "-D, agent " +
             std::to_string(a["id"].integer()) + " (" + plant.type_name() + ") in " + std::to_string(m) +
             "-D; synchronization compares their positions, so mix only plants whose task spaces agree");
    }
  }
}

/// The trajectory lives in the agents' task space, and every desired point must be reachable. An
/// unmodified fleet member out of reach is reported at its template (`template_of`, by id).
void check_trajectory(const Scenario& s, const ConfigNode& root, const std::map<int, ConfigNode>& template_of) {
  const AgentSpec& first = s.agents.front();
  const int m0 = make_model(first.plant)->task_dim();
  const ConfigNode traj = root["trajectory"];
  if (s.trajectory.dim() != m0) {
    traj["offset"].fail("expected " + std::to_string(m0) + " axes, the agents' task space (" + first.plant.type_name() +
                        " moves in " + std::to_string(m0) + "-D), got " + std::to_string(s.trajectory.dim()));
  }
  // Workspace: sample Xd every 10 ms, over one period when the path repeats (every moving axis at
  // one frequency), at most kMaxReachSamples times per agent. A fleet's URDF and Omni members share
  // their template's plant (fleet.perturb changes planar arms only): one check per template.
  double horizon = s.duration, frequency = 0.0;
  bool periodic = true;
  for (int a = 0; a < s.trajectory.dim(); ++a) {
    const double w = std::abs(s.trajectory.omega[a]);
    if (s.trajectory.amplitude[a] == 0.0 || w == 0.0) continue;
    periodic = periodic && (frequency == 0.0 || w == frequency);
    frequency = w;
  }
  if (periodic) horizon = frequency > 0.0 ? std::min(horizon, 2.0 * M_PI / frequency) : 0.0;
  const double step = std::max(0.01, horizon / static_cast<double>(kMaxReachSamples));
  std::set<std::string> checked_templates;
  for (size_t i = 0; i < s.agents.size(); ++i) {
    const auto from_template = template_of.find(s.agents[i].id);
    if (from_template != template_of.end() && s.agents[i].plant.type != PlantSpec::Type::kPlanarArm &&
        !checked_templates.insert(from_template->second.path()).second) {
      continue;
    }
    for (long k = 0; k * step <= horizon + 1e-12; ++k) {
      const double t = static_cast<double>(k) * step;
      const VecX xd = s.trajectory.at(t).x;
      if (!reachable(s.agents[i].plant, xd)) {
        std::ostringstream reach;
        reach << "Xd(" << t << " s) = (" << xd.transpose() << ") m is out of reach of the "
              << s.agents[i].plant.type_name() << " or beyond its joint ranges";
        const std::string id = std::to_string(s.agents[i].id);
        const auto tmpl = template_of.find(s.agents[i].id);
        if (tmpl != template_of.end()) {
          tmpl->second.fail("agent " + id + ", this template perturbed by fleet.perturb, cannot follow the path: " +
                            reach.str());
        }
        traj.fail("expected a path inside agent " + id + "'s workspace; " + reach.str());
      }
    }
  }
}

/// A trace file of "t, delay" lines [s] (a header line and '#' comments are skipped).
std::vector<netem::TracePoint> read_trace(const ConfigNode& node, const std::string& scenario_file) {
  const std::filesystem::path path = std::filesystem::path(scenario_file).parent_path() / node.text();
  const std::string refusal = file_refusal(path.string(), kMaxDataFileBytes, "a trace file");
  if (!refusal.empty()) node.fail("the trace file " + path.string() + ": " + refusal);
  std::ifstream in(path);
  if (!in) node.fail("cannot read the trace file " + path.string());
  std::vector<netem::TracePoint> points;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    double t = 0.0, delay = 0.0;
    char comma = 0;
    std::istringstream row(line);
    if (!(row >> t >> comma >> delay) || comma != ',') {
      if (points.empty() && number == 1) continue;  // header
      node.fail(path.string() + ":" + std::to_string(number) + ": expected 't, delay'");
    }
    points.push_back({t, delay});
  }
  return points;
}

/// A link's `delay` block: a recorded trace, or an offset and sinusoid terms.
struct DelayKeys {
  double offset = 0.0;
  std::vector<netem::SinusoidTerm> terms;
  std::string trace;
};

template <class Keys>
void describe(Keys& k, DelayKeys& d) {
  k.optional("offset", d.offset);
  k.optional("terms", d.terms);
  k.optional("trace", d.trace);
}

netem::DelayModel parse_delay(const ConfigNode& node, const std::string& scenario_file) {
  const DelayKeys keys = read_block<DelayKeys>(node);
  try {
    if (node.has("trace")) {
      if (node.has("offset") || node.has("terms")) node.fail("set trace, or offset and terms, not both");
      return netem::DelayModel::from_trace(read_trace(node["trace"], scenario_file));
    }
    return netem::DelayModel(keys.offset, keys.terms);
  } catch (const ConfigError&) {
    throw;
  } catch (const std::invalid_argument& e) {
    node.fail(e.what());
  }
}

/// The seed of one directed link's random streams, from the scenario seed and the link's ends.
std::uint64_t link_seed(std::uint64_t scenario_seed, int from_id, int to_id) {
  return scenario_seed * 0x9e3779b97f4a7c15ULL + static_cast<std::uint64_t>(from_id) * 1000003ULL +
         static_cast<std::uint64_t>(to_id);
}

/// The DDS Security directory, relative to the scenario file's own.
std::string parse_security_dir(const ConfigNode& security, const std::string& scenario_file) {
  security.expect_keys({"dir"});
  const ConfigNode dir = security["dir"];
  const std::string path = (std::filesystem::path(scenario_file).parent_path() / dir.text()).string();
  if (!std::filesystem::is_directory(path)) {
    dir.fail("expected a directory of DDS Security material (deploy/security/generate.sh), got " + path);
  }
  return path;
}

/// The ranges of the scenario's own top-level numbers (docs/scenarios.md), and a whole number of
/// control steps.
void check_ranges(const Scenario& s) {
  const auto positive = [](double value, const char* field) {
    if (!(value > 0.0)) {
      std::ostringstream got;
      got << "expected a positive number, got " << value;
      throw FieldError(field, got.str());
    }
  };
  // The name is the default output directory's last component (runs/<name>): one plain file
  // name, so that no name writes outside runs/ ("../x", "a/b") or into runs/ itself ("").
  const bool plain = !s.name.empty() && s.name.size() <= kMaxNameLength && s.name.front() != '.' &&
                     std::all_of(s.name.begin(), s.name.end(), [](unsigned char c) {
                       return std::isalnum(c) || c == '-' || c == '_' || c == '.';
                     });
  if (!plain) {
    throw FieldError("name", "expected 1 to " + std::to_string(kMaxNameLength) +
                                 " letters, digits, '-', '_' or '.', not beginning with '.' (it names runs/<name>)");
  }
  positive(s.duration, "duration");
  positive(s.dt, "dt");
  positive(s.wire_max_abs_value, "wire.max_abs_value");
  if (!(s.duration / s.dt <= static_cast<double>(kMaxSteps))) {  // before steps() rounds it to a long
    std::ostringstream got;
    got << "expected at most " << kMaxSteps << " control steps dt, got " << s.duration / s.dt;
    throw FieldError("duration", got.str());
  }
  if (std::abs(s.steps() * s.dt - s.duration) > 1e-9 * s.duration) {
    throw FieldError("duration", "expected a whole number of control steps dt");
  }
  if (s.substeps < 1 || s.substeps > kMaxSubsteps) {
    throw FieldError("integrator.substeps",
                     "expected an integer in [1, " + std::to_string(kMaxSubsteps) + "] (kMaxSubsteps)");
  }
  positive(s.sample_period, "output.sample_period");
  if (s.sample_period < s.dt) throw FieldError("output.sample_period", "expected at least dt");
  if (s.ks < 0.0) throw FieldError("sync.Ks", "expected Ks >= 0");
  positive(s.sync_d, "sync.d");
}

/// Xd(t) = offset + amplitude sin(omega t + phase), per axis; offset sets the axis count.
SinusoidTrajectory parse_trajectory(const ConfigNode& traj) {
  traj.expect_keys({"offset", "amplitude", "omega", "phase"});
  const std::vector<double> offset = traj["offset"].numbers();
  const int m = static_cast<int>(offset.size());
  if (m > kMaxTaskDim) traj["offset"].fail("expected at most " + std::to_string(kMaxTaskDim) + " axes");
  auto axis_vector = [&](const char* key, double fallback) {
    const std::vector<double> v = traj.has(key) ? traj[key].numbers(m, "one per axis of offset")
                                                : std::vector<double>(m, fallback);
    return VecX(Eigen::Map<const Eigen::VectorXd>(v.data(), m));
  };
  return {axis_vector("offset", 0.0), axis_vector("amplitude", 0.0), axis_vector("omega", 0.0),
          axis_vector("phase", 0.0)};
}

/// The scenario-wide `controller` block, whose keys every agent's own block may override.
std::optional<ConfigNode> parse_controller_defaults(const ConfigNode& root) {
  std::optional<ConfigNode> defaults = root.find("controller");
  if (defaults) expect_controller_keys(*defaults);
  return defaults;
}

/// Fills s.agents in scenario order; returns each agent id's index in s.agents.
std::map<int, int> parse_agents(const ConfigNode& root, const std::vector<ConfigNode>& agents,
                                const std::optional<ConfigNode>& controller_defaults, Scenario& s) {
  check_one_task_space(agents);
  std::map<int, int> index_of_id;
  for (const ConfigNode& a : agents) {
    s.agents.push_back(parse_agent(a, controller_defaults, s.dt));
    if (!index_of_id.emplace(s.agents.back().id, static_cast<int>(s.agents.size()) - 1).second) {
      a["id"].fail("agent id " + std::to_string(s.agents.back().id) + " is used twice");
    }
  }
  if (s.agents.empty()) root["agents"].fail("expected at least one agent");
  return index_of_id;
}

/// The 0-based index in s.agents of the agent a link entry names by id.
int agent_index(const ConfigNode& id_node, const std::map<int, int>& index_of_id) {
  const auto it = index_of_id.find(id_node.integer());
  if (it == index_of_id.end()) id_node.fail("no agent has id " + id_node.text());
  return it->second;
}

/// The directed links an entry names as (from, to) agent indices: both ways for `between`.
std::vector<std::pair<int, int>> link_directions(const ConfigNode& entry, const std::map<int, int>& index_of_id) {
  if (!entry.has("between")) {
    return {{agent_index(entry["from"], index_of_id), agent_index(entry["to"], index_of_id)}};
  }
  if (entry.has("from") || entry.has("to")) entry.fail("set between or from/to, not both");
  const std::vector<ConfigNode> ends = entry["between"].items();
  if (ends.size() != 2) entry["between"].fail("expected two agent ids");
  const int a = agent_index(ends[0], index_of_id), b = agent_index(ends[1], index_of_id);
  return {{a, b}, {b, a}};
}

/// Delay T(t) and impairments of a link entry, read into `link` with its buffer and d; the
/// seed is set per direction.
void read_link_settings(const ConfigNode& entry, const std::string& scenario_file, LinkSpec& link) {
  read_block_into(entry, link);
  if (entry.has("delay")) link.model.delay = parse_delay(entry["delay"], scenario_file);
  label_field_error(entry, [&] { netem::LinkModel{link.model}; });
  if (link.buffer) {
    label_field_error(entry["buffer"], [&] { netem::check(*link.buffer); });
  } else if (link.model.impaired()) {
    link.buffer = netem::JitterBufferOptions{};  // what arrives is what plays
  }
  if (!(link.d > 0.0)) entry["d"].fail("expected a positive number");
}

/// A link entry's own `seed`, if it sets one.
std::optional<std::uint64_t> own_seed(const ConfigNode& entry) {
  if (auto seed = entry.find("seed")) return value_of<std::uint64_t>(*seed);
  return std::nullopt;
}

/// Appends one directed link of `entry` to s.links, once per (from, to) in `seen`.
void add_link(const ConfigNode& entry, const LinkSpec& link, std::set<std::pair<int, int>>& seen, Scenario& s) {
  const std::string name =
      "link " + std::to_string(s.agents[link.from].id) + "->" + std::to_string(s.agents[link.to].id);
  if (link.from == link.to) entry.fail(name + " is a self-loop");
  if (!seen.insert({link.from, link.to}).second) entry.fail(name + " is listed twice");
  if (!(link.history_span() / s.dt <= static_cast<double>(kMaxLinkHistorySteps))) {
    std::ostringstream got;
    got << name << ": its longest delay, with the jitter buffer's playout and window, spans "
        << link.history_span() / s.dt << " control steps, and a link holds at most " << kMaxLinkHistorySteps
        << " in memory (kMaxLinkHistorySteps)";
    entry.fail(got.str());
  }
  // eq. (22): the theorems need dT/dt < 1; eq. (24): d_ji^2 <= 1 - max dT/dt.
  const double rate = link.model.delay.rate_bound();
  if (s.law == SyncLaw::kDelayCompensated && link.d * link.d > 1.0 - rate + 1e-12) {
    entry.fail(name + ": d = " + std::to_string(link.d) + " violates eq. 24 (d^2 <= 1 - max dT/dt = " +
               std::to_string(1.0 - rate) + ")");
  }
  if (rate >= 1.0) {
    s.warnings.push_back(name + ": max dT/dt = " + std::to_string(rate) +
                         " >= 1 violates eq. 22; the paper's guarantees do not hold");
  }
  s.links.push_back(link);
}

/// Fills s.links from link entries, generated or hand-written; a link without its own d takes
/// sync.d.
void parse_links(const std::vector<ConfigNode>& entries, const std::map<int, int>& index_of_id, Scenario& s) {
  std::set<std::pair<int, int>> seen;  // a hand-written link may not repeat a generated one either
  for (const LinkSpec& l : s.links) seen.insert({l.from, l.to});
  for (const ConfigNode& l : entries) {
    LinkSpec link;
    link.d = s.sync_d;
    read_link_settings(l, s.file, link);
    const std::vector<std::pair<int, int>> directions = link_directions(l, index_of_id);
    const std::optional<std::uint64_t> seed = own_seed(l);
    for (const auto& [from, to] : directions) {
      link.from = from;
      link.to = to;
      link.model.seed = seed ? *seed + static_cast<std::uint64_t>(from)
                             : link_seed(s.seed, s.agents[from].id, s.agents[to].id);
      add_link(l, link, seen, s);
    }
  }
}

/// The key a graph-wide error names: `links` if the file writes links, else `topology`.
ConfigNode graph_key(const ConfigNode& root) {
  if (auto links = root.find("links"); links && !links->items().empty()) return *links;
  if (auto topology = root.find("topology")) return *topology;
  return root;
}

/// An agent node keeps at most kMaxIncomingLinks incoming links (AgentNode). Counted over the
/// generated links first, so that a topology too dense for it is reported as such.
void check_incoming_limit(const ConfigNode& key, const Scenario& s, size_t link_count) {
  std::vector<int> incoming(s.agents.size(), 0);
  for (size_t k = 0; k < link_count; ++k) {
    const int to = s.links[k].to;
    if (++incoming[to] > kMaxIncomingLinks) {
      key.fail("agent " + std::to_string(s.agents[to].id) + " receives more than " + std::to_string(kMaxIncomingLinks) +
               " links, the most an agent takes (kMaxIncomingLinks)");
    }
  }
}

void check_graph(const ConfigNode& root, const CommunicationGraph& graph) {
  const ConfigNode key = graph_key(root);
  if (auto why = graph.balance_violation()) key.fail("the graph is not balanced: " + *why);
  if (auto why = graph.connectivity_violation()) key.fail("the graph is not strongly connected: " + *why);
}

/// The `operator` block (docs/operator.md): the leader, the link from the coordinator, the limits
/// and filters, and an optional recorded trace to replay.
OperatorSpec parse_operator(const ConfigNode& node, const std::map<int, int>& index_of_id, const Scenario& s) {
  OperatorSpec op;
  read_block_into(node, op);
  op.agent = agent_index(node["agent"], index_of_id);
  const int m = s.trajectory.dim();
  if (op.mode != OperatorMode::kForce && node.has("force")) node["force"].fail("expected only with mode: force");
  // Force mode leaves the leader's Xd nominal: there is no operator reference to relay.
  if (op.followers.share && op.mode == OperatorMode::kForce) {
    node["followers"]["share"].fail("expected false with mode: force");
  }
  if (auto link = node.find("link")) {
    read_block_into(*link, op.link);
    if (link->has("delay")) op.link.delay = parse_delay((*link)["delay"], s.file);
    label_field_error(*link, [&] { netem::LinkModel{op.link}; });
    // Its own stream: the coordinator is "agent 0" of link_seed.
    op.link.seed = own_seed(*link).value_or(link_seed(s.seed, 0, s.agents[op.agent].id));
  }
  const ConfigNode box = node["limits"]["workspace"];
  for (const char* end : {"min", "max"}) {
    if (box[end].yaml().size() != static_cast<std::size_t>(m)) {
      box[end].fail("expected " + std::to_string(m) + " numbers (one per task axis), got " +
                    std::to_string(box[end].yaml().size()));
    }
  }
  label_field_error(node, [&] { op.check(s.dt); });
  // Every target the leader may be given must be reachable, by the leader and by the followers
  // it pulls there through the graph: a grid of 11 points per axis.
  const int points = static_cast<int>(std::pow(11, m));
  for (const AgentSpec& agent : s.agents) {
    for (int g = 0; g < points; ++g) {
      VecX x(m);
      for (int a = 0, rest = g; a < m; ++a, rest /= 11) {
        x[a] = op.workspace_min[a] + (op.workspace_max[a] - op.workspace_min[a]) * (rest % 11) / 10.0;
      }
      if (!reachable(agent.plant, x)) {
        std::ostringstream where;
        where << "(" << x.transpose() << ") m";
        box.fail("expected a box inside every agent's reach; " + where.str() + " is out of reach of agent " +
                 std::to_string(agent.id) + " (" + agent.plant.type_name() + ")");
      }
    }
  }
  if (auto trace = node.find("trace")) {
    op.trace = (std::filesystem::path(s.file).parent_path() / trace->text()).string();
    try {
      op.trace_rows = read_operator_trace(op.trace, m);
    } catch (const std::runtime_error& e) {
      trace->fail(std::string("expected an operator.csv of this scenario: ") + e.what());
    }
  }
  // A replay stands in for every live source: `--set operator.trace=...` replays a scripted run.
  if (auto script = node.find("script"); script && !node.has("trace")) {
    try {
      op.script = read_operator_script((std::filesystem::path(s.file).parent_path() / script->text()).string());
    } catch (const std::runtime_error& e) {
      script->fail(std::string("expected an operator script: ") + e.what());
    }
  }
  return op;
}

}  // namespace

std::string to_string(SyncLaw law) {
  switch (law) {
    case SyncLaw::kNone: return "none";
    case SyncLaw::kOutput: return "eq17";
    case SyncLaw::kDelayCompensated: return "eq25";
  }
  return "?";
}

double LinkSpec::history_span() const {
  double span = model.max_delay();
  if (buffer) span += buffer->playout_delay + (buffer->adaptive ? buffer->window : 0.0);
  return span;
}

long Scenario::steps() const { return std::lround(duration / dt); }
long Scenario::sample_every() const { return std::max(1L, std::lround(sample_period / dt)); }

std::vector<int> Scenario::agent_ids() const {
  std::vector<int> ids;
  for (const AgentSpec& a : agents) ids.push_back(a.id);
  return ids;
}

CommunicationGraph Scenario::graph() const {
  std::vector<DirectedLink> directed;
  for (const LinkSpec& l : links) directed.push_back({l.from, l.to});
  return CommunicationGraph(agent_ids(), std::move(directed));
}

Scenario load_scenario(const std::string& file, const std::vector<std::string>& overrides) {
  YAML::Node root_yaml = ConfigNode::load_with_extends(file);
  for (const std::string& assignment : overrides) apply_override(root_yaml, assignment);
  const ConfigNode root(root_yaml, file, "");

  // Sections are read in a fixed order: a file with several errors always reports the same one.
  Scenario s;
  s.file = file;
  s.resolved_yaml = canonical_yaml(root_yaml);
  s.scenario_sha256 = sha256_hex(s.resolved_yaml);
  read_block_into(root, s);
  label_field_error(root, [&] { s.failure.check(s.dt); }, "failure.");  // its defaults too: dt may exceed them
  if (auto security = root.find("security")) s.security_dir = parse_security_dir(*security, file);
  label_field_error(root, [&] { check_ranges(s); });
  s.trajectory = parse_trajectory(root["trajectory"]);
  const std::optional<ConfigNode> controller_defaults = parse_controller_defaults(root);
  const AgentEntries agents = expand_agents(root, s.seed);
  const std::map<int, int> index_of_id = parse_agents(root, agents.entries, controller_defaults, s);
  check_trajectory(s, root, agents.template_of);

  if (auto topology = root.find("topology")) {
    parse_links(expand_topology(*topology, s.agent_ids(), s.seed), index_of_id, s);
    check_incoming_limit(*topology, s, s.links.size());
  }
  if (auto links = root.find("links")) parse_links(links->items(), index_of_id, s);
  check_incoming_limit(graph_key(root), s, s.links.size());
  check_graph(root, s.graph());
  if (auto op = root.find("operator")) s.operator_spec = parse_operator(*op, index_of_id, s);
  return s;
}

}  // namespace tasksync
