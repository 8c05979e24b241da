#include "control/scenario.hpp"

#include <cstdio>
#include <filesystem>
#include <limits>

#include "control/control_coordinates.hpp"
#include "core/input_bounds.hpp"
#include "core/joint_trajectory.hpp"
#include "core/kinematics.hpp"
#include "core/robot_file.hpp"
#include "core/rotation.hpp"
#include "core/state_file.hpp"

namespace srw {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

std::string resolvePath(const std::string& scenario_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(scenario_file).parent_path() / p).lexically_normal().string();
}

// A duration, step or interval [s]: positive, within the limits of
// core/input_bounds.hpp (step counts stay far from overflow).
double timeSpan(const YamlField& field) {
  field.positiveNumber();
  return field.numberWithin(bounds::kMinTimeStep, bounds::kMaxDuration, "s");
}

bool isWord(const YamlField& field, const char* word) {
  return field.node().IsScalar() && field.node().Scalar() == word;
}

std::string choice(const YamlField& field, std::initializer_list<const char*> options) {
  const std::string value = field.string();
  std::string list;
  for (const char* option : options) {
    if (value == option) return value;
    list += std::string(list.empty() ? "" : ", ") + option;
  }
  field.fail("unknown value '" + value + "' (expected one of: " + list + ")");
}

// `validate(value, field)` checks one entry (sign conventions differ by use).
template <typename Check>
VecX readBaseAndJoints(const Model& model, const YamlField& map, bool robot_torques_allowed, Check check) {
  map.allowOnly({"base", "joints"});
  VecX values(3 + model.nj);
  const YamlField base = map["base"];
  if (base.isSequence()) {
    const std::vector<double> v = base.numbers(3);
    for (int i = 0; i < 3; ++i) {
      check(v[i], base.at(i));
      values[i] = v[i];
    }
  } else {
    const double v = base.number();
    check(v, base);
    values.head<3>().setConstant(v);
  }
  const YamlField joints = map["joints"];
  if (robot_torques_allowed && isWord(joints, "robot")) {
    for (int j = 0; j < model.nj; ++j) {
      const Body& body = model.bodies[model.joint_body[j]];
      if (!body.limits.torque)
        joints.fail("the robot file gives no torque limit for the joint of " + body.name);
      values[3 + j] = *body.limits.torque;
    }
  } else if (joints.isSequence()) {
    if (joints.size() != model.arms.size())
      joints.fail("expected one list per arm (" + std::to_string(model.arms.size()) + "), got " +
                  std::to_string(joints.size()));
    for (std::size_t a = 0; a < model.arms.size(); ++a) {
      const Arm& arm = model.arms[a];
      const YamlField list = joints.at(a);
      const std::vector<double> v = list.numbers(static_cast<int>(arm.bodies.size()));
      for (std::size_t j = 0; j < v.size(); ++j) {
        check(v[j], list.at(j));
        values[3 + arm.first_joint + j] = v[j];
      }
    }
  } else if (joints.node().IsMap()) {
    joints.allowOnly({"all_arms"});
    const YamlField all = joints["all_arms"];
    for (const Arm& arm : model.arms) {
      const std::vector<double> v = all.numbers(static_cast<int>(arm.bodies.size()));
      for (std::size_t j = 0; j < v.size(); ++j) {
        check(v[j], all.at(j));
        values[3 + arm.first_joint + j] = v[j];
      }
    }
  } else {
    const double v = joints.number();
    check(v, joints);
    values.tail(model.nj).setConstant(v);
  }
  return values;
}

VecX readLimits(const Model& model, const YamlField& field, bool rate) {
  const double none = kInfinity;
  if (isWord(field, "none")) return VecX::Constant(3 + model.nj, none);
  return readBaseAndJoints(model, field, !rate, [rate](double v, const YamlField& at) {
    if (rate ? !(v > 0.0) : v < 0.0)
      at.fail(rate ? "rate limits must be positive" : "torque limits must not be negative (0 = no actuator)");
  });
}

RobotState readState(const Model& model, const YamlField& map) {
  if (!map.node().IsMap()) map.fail("expected a state map with 'base' and/or 'joints'");
  map.allowOnly({"base", "joints"});
  return readRobotState(model, map);
}

}  // namespace

MatX readGainMatrix(const Model& model, const YamlField& field) {
  const int n = 3 + model.nj;
  auto positive = [](double v, const YamlField& at) {
    if (!(v > 0.0)) at.fail("gains must be positive");
  };
  if (field.node().IsScalar()) {
    const double v = field.positiveNumber();
    return v * MatX::Identity(n, n);
  }
  if (!field.node().IsMap()) field.fail("expected a number, {diagonal: [...]}, {base: .., joints: ..} or {matrix: [[...]]}");
  if (field.has("diagonal")) {
    field.allowOnly({"diagonal"});
    const YamlField diagonal = field["diagonal"];
    const std::vector<double> v = diagonal.numbers(n);
    VecX d(n);
    for (int i = 0; i < n; ++i) {
      positive(v[i], diagonal.at(i));
      d[i] = v[i];
    }
    return d.asDiagonal();
  }
  if (field.has("matrix")) {
    field.allowOnly({"matrix"});
    const YamlField rows = field["matrix"];
    if (rows.size() != static_cast<std::size_t>(n))
      rows.fail("expected " + std::to_string(n) + " rows, got " + std::to_string(rows.size()));
    MatX A(n, n);
    for (int r = 0; r < n; ++r) {
      const std::vector<double> v = rows.at(r).numbers(n);
      for (int c = 0; c < n; ++c) A(r, c) = v[c];
    }
    return A;
  }
  return readBaseAndJoints(model, field, false, positive).asDiagonal();
}

TrackingGains readGains(const Model& model, const YamlField& map) {
  const int n = 3 + model.nj;
  TrackingGains gains;
  gains.K = readGainMatrix(model, map["K"]);
  gains.Lambda = MatX::Identity(n, n);
  if (auto lambda = map.optional("Lambda")) gains.Lambda = readGainMatrix(model, *lambda);
  try {
    validateGains(gains, n);
  } catch (const std::invalid_argument& error) {
    map.fail(error.what());
  }
  return gains;
}

CommandShaping readCommandShaping(const YamlField& field) {
  CommandShaping shaping;
  if (isWord(field, "none")) return shaping;
  field.allowOnly({"torque_fraction", "intervals"});
  shaping.enabled = true;
  if (auto fraction = field.optional("torque_fraction")) {
    shaping.torque_fraction = fraction->positiveNumber();
    if (shaping.torque_fraction > 1.0) fraction->fail("must be in (0, 1] (a share of each torque limit)");
  }
  if (auto intervals = field.optional("intervals")) {
    shaping.intervals = intervals->integer();
    if (shaping.intervals < 2 || shaping.intervals > kMaxShapingIntervals)
      intervals->fail("must be in [2, " + std::to_string(kMaxShapingIntervals) + "]");
  }
  return shaping;
}

GainsFile loadGainsFile(const Model& model, const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  root.allowOnly({"format", "K", "Lambda", "shaping"});
  checkFormat(root, "srw-gains/1", FormatHeader::Optional);
  GainsFile file;
  file.gains = readGains(model, root);
  if (auto shaping = root.optional("shaping")) file.shaping = readCommandShaping(*shaping);
  return file;
}

namespace {

std::string number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

std::string numberList(const VecX& v) {
  std::string out = "[";
  for (int i = 0; i < v.size(); ++i) out += (i ? ", " : "") + number(v[i]);
  return out + "]";
}

// `key: {diagonal: [...]}` for a diagonal matrix, else `key:\n matrix: rows`,
// each line after `indent`.
std::string gainMatrixYaml(const std::string& key, const MatX& A, const std::string& indent) {
  const bool diagonal = (A - MatX(A.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  if (diagonal) return indent + key + ": {diagonal: " + numberList(A.diagonal()) + "}\n";
  std::string out = indent + key + ":\n" + indent + "  matrix:\n";
  for (int r = 0; r < A.rows(); ++r) out += indent + "    - " + numberList(A.row(r).transpose()) + "\n";
  return out;
}

// Per arm lists of the joints' entries of a control-coordinate vector.
std::string perArmLists(const Model& model, const VecX& values, int offset) {
  std::string out = "[";
  for (std::size_t a = 0; a < model.arms.size(); ++a) {
    const Arm& arm = model.arms[a];
    out += (a ? ", " : "") + numberList(values.segment(offset + arm.first_joint, arm.bodies.size()));
  }
  return out + "]";
}

std::string limitsYaml(const Model& model, const VecX& limits, const char* what) {
  const bool all_infinite = (limits.array() == kInfinity).all();
  if (all_infinite) return "none";
  if (!limits.allFinite())
    throw std::invalid_argument(std::string("formatScenarioYaml: ") + what + " mix finite and infinite values");
  return "{base: " + numberList(limits.head<3>()) + ", joints: " + perArmLists(model, limits, 3) + "}";
}

}  // namespace

std::string formatGainsYaml(const Model& model, const TrackingGains& gains,
                            const std::optional<CommandShaping>& shaping) {
  validateGains(gains, 3 + model.nj);
  const std::vector<std::string> names = controlCoordinateNames(model);
  std::string out = "# Gains of the tracking law Tc = Mc (K e_dot + Lambda s + Theta_d_dd), s = e_dot + K e [1/s].\n";
  out += "# Coordinate order:";
  for (const std::string& name : names) out += " " + name;
  out += "\nformat: srw-gains/1\n";
  char buffer[40];
  auto matrix = [&](const char* key, const MatX& A) { out += gainMatrixYaml(key, A, ""); };
  matrix("K", gains.K);
  matrix("Lambda", gains.Lambda);
  if (shaping) {
    if (!shaping->enabled) {
      out += "shaping: none\n";
    } else {
      std::snprintf(buffer, sizeof buffer, "%.17g", shaping->torque_fraction);
      out += std::string("shaping: {torque_fraction: ") + buffer +
             ", intervals: " + std::to_string(shaping->intervals) + "}\n";
    }
  }
  return out;
}

LoadedScenario loadScenarioFile(const std::string& file_name) {
  const YamlField root = loadYamlFile(file_name);
  // `tuning` is srtune's section (control/tuning/tuning_settings.hpp); the executor ignores it.
  root.allowOnly({"format", "name", "description", "robot", "initial_state", "reference", "controller", "simulation",
                  "analysis", "tuning"});
  checkFormat(root, "srw-scenario/1", FormatHeader::Required);

  LoadedScenario loaded;
  Scenario& scenario = loaded.scenario;
  scenario.source = file_name;
  scenario.name = root.has("name") ? root["name"].string()
                                   : std::filesystem::path(file_name).stem().string();
  const YamlField robot = root["robot"];
  scenario.robot_file = resolvePath(file_name, robot.string());
  if (!std::filesystem::exists(scenario.robot_file))
    robot.fail("robot file '" + scenario.robot_file + "' does not exist");
  if (std::filesystem::is_directory(scenario.robot_file))
    robot.fail("'" + scenario.robot_file + "' is a directory, not a robot file");
  loaded.model = loadRobotFile(scenario.robot_file);
  const Model& model = loaded.model;
  const int n = 3 + model.nj;

  scenario.initial_state = readState(model, root["initial_state"]);

  const YamlField reference = root["reference"];
  reference.allowOnly({"setpoint", "trajectory"});
  if (reference.has("setpoint") == reference.has("trajectory"))
    reference.fail("give exactly one of 'setpoint' and 'trajectory'");
  if (auto setpoint = reference.optional("setpoint")) {
    const RobotState state = readState(model, *setpoint);
    if (state.u.cwiseAbs().maxCoeff() != 0.0) setpoint->fail("a set-point has no rates or velocities");
    VecX theta(n);
    controlCoordinates(model, state.q, theta);
    scenario.reference = Reference::setpoint(theta);
  } else {
    const YamlField trajectory = reference["trajectory"];
    const std::string path = resolvePath(file_name, trajectory.string());
    scenario.reference = Reference::trajectory(model, readJointTrajectoryCsv(path), path);
  }

  const YamlField controller = root["controller"];
  controller.allowOnly({"gains", "control_model", "base_attitude", "period", "model_update_interval",
                        "torque_limits", "torque_rate_limits", "shaping", "feedforward"});
  ControllerSettings& control = scenario.controller;
  const YamlField gains = controller["gains"];
  if (gains.has("file")) {
    gains.allowOnly({"file"});
    const GainsFile file = loadGainsFile(model, resolvePath(file_name, gains["file"].string()));
    control.gains = file.gains;
    if (file.shaping) control.shaping = *file.shaping;
    // The gains were tuned with that shaping: a scenario may repeat it, not change it.
    if (auto own = controller.optional("shaping"); own && file.shaping) {
      const CommandShaping mine = readCommandShaping(*own);
      if (mine.enabled != file.shaping->enabled || mine.torque_fraction != file.shaping->torque_fraction ||
          mine.intervals != file.shaping->intervals)
        own->fail("differs from the shaping the gains file " + gains["file"].string() + " was tuned with");
    }
  } else {
    gains.allowOnly({"K", "Lambda"});
    control.gains = readGains(model, gains);
  }
  if (auto shaping = controller.optional("shaping")) control.shaping = readCommandShaping(*shaping);
  control.model_kind = ControlModelKind::Paper;
  if (auto kind = controller.optional("control_model"))
    control.model_kind =
        choice(*kind, {"paper", "zero_linear_momentum"}) == "paper" ? ControlModelKind::Paper : ControlModelKind::ZeroLinearMomentum;
  if (auto feedforward = controller.optional("feedforward"))
    control.feedforward = choice(*feedforward, {"control_model", "inverse_dynamics"}) == "control_model"
                              ? FeedForward::ControlModel
                              : FeedForward::InverseDynamics;
  if (auto attitude = controller.optional("base_attitude"))
    control.attitude_control = choice(*attitude, {"controlled", "free"}) == "controlled";
  control.period = controller["period"].nonNegativeNumber();
  if (control.period != 0.0) timeSpan(controller["period"]);
  control.limits.torque = readLimits(model, controller["torque_limits"], false);
  control.limits.rate = VecX::Constant(n, kInfinity);
  if (auto rate = controller.optional("torque_rate_limits")) control.limits.rate = readLimits(model, *rate, true);

  const YamlField simulation_field = root["simulation"];
  simulation_field.allowOnly({"duration", "plant", "integrator", "step", "tolerances", "output_interval"});
  SimulationSettings& simulation = scenario.simulation;
  simulation.duration = timeSpan(simulation_field["duration"]);
  if (auto plant = simulation_field.optional("plant"))
    simulation.plant = choice(*plant, {"full", "control_model"}) == "full" ? PlantKind::FullNonlinear : PlantKind::ControlModel;
  if (auto integrator = simulation_field.optional("integrator"))
    simulation.integrator = choice(*integrator, {"rk4", "dormand_prince"}) == "rk4" ? IntegratorKind::RungeKutta4
                                                                                   : IntegratorKind::DormandPrince;
  const bool rk4 = simulation.integrator == IntegratorKind::RungeKutta4;
  if (auto step = simulation_field.optional("step")) {
    simulation.step = timeSpan(*step);
  } else if (rk4) {
    if (control.period == 0.0) simulation_field.fail("'step' is required with a continuous law (period 0)");
    simulation.step = control.period;
  }
  if (auto tolerances = simulation_field.optional("tolerances")) {
    tolerances->allowOnly({"relative", "absolute"});
    if (auto r = tolerances->optional("relative")) simulation.adaptive.relative_tolerance = r->positiveNumber();
    if (auto a = tolerances->optional("absolute")) simulation.adaptive.absolute_tolerance = a->positiveNumber();
  }
  simulation.output_interval = std::max(control.period, 0.01);
  if (auto output = simulation_field.optional("output_interval")) simulation.output_interval = timeSpan(*output);
  const double interval = control.period > 0.0 ? control.period : (rk4 ? simulation.step : simulation.output_interval);
  control.model_update_interval = interval;
  if (auto update = controller.optional("model_update_interval"))
    control.model_update_interval = timeSpan(*update);
  simulation.adaptive.max_step = std::min(simulation.adaptive.max_step, interval);
  simulation.adaptive.initial_step = std::min(simulation.adaptive.initial_step, interval);

  if (auto analysis_field = root.optional("analysis")) {
    analysis_field->allowOnly({"settling_band", "precision", "sign_change_deadband"});
    AnalysisSettings& analysis = scenario.analysis;
    if (auto band = analysis_field->optional("settling_band")) analysis.settling_band = band->positiveNumber();
    if (auto precision = analysis_field->optional("precision")) analysis.precision = precision->positiveNumber();
    if (auto deadband = analysis_field->optional("sign_change_deadband"))
      analysis.sign_change_deadband = deadband->nonNegativeNumber();
  }

  try {
    validateScenario(model, scenario);
  } catch (const InputError& error) {
    throw error.inFile(file_name);
  }
  return loaded;
}

std::string formatScenarioYaml(const Model& model, const Scenario& scenario, const std::string& trajectory_file,
                               const std::string& comment) {
  validateScenario(model, scenario);
  std::string out;
  std::size_t begin = 0;
  while (!comment.empty() && begin <= comment.size()) {
    const std::size_t end = std::min(comment.find('\n', begin), comment.size());
    out += "# " + comment.substr(begin, end - begin) + "\n";
    begin = end + 1;
  }
  out += "format: srw-scenario/1\n";
  out += "name: " + (scenario.name.empty() ? std::string("scenario") : scenario.name) + "\n";
  out += "robot: " + scenario.robot_file + "\n";
  const RobotState& start = scenario.initial_state;
  const Eigen::Vector4d quaternion = start.q.segment<4>(3).normalized();
  VecX joints(3 + model.nj), rates(3 + model.nj);
  joints.tail(model.nj) = start.q.tail(model.nj);
  rates.tail(model.nj) = start.u.tail(model.nj);
  out += "initial_state:\n  base:\n";
  out += "    position: " + numberList(start.q.head<3>()) + "\n";
  out += "    attitude_quaternion: " + numberList(quaternion) + "\n";
  out += "    velocity: " + numberList(start.u.head<3>()) + "\n";
  out += "    angular_velocity: " + numberList(start.u.segment<3>(3)) + "\n";
  out += "  joints:\n    unit: rad\n";
  out += "    positions: " + perArmLists(model, joints, 3) + "\n";
  out += "    rates: " + perArmLists(model, rates, 3) + "\n";
  out += "reference:\n";
  if (scenario.reference.isTrajectory()) {
    out += "  trajectory: " + trajectory_file + "\n";
  } else {
    TrackingReference at;
    TrackingReference scratch;
    scenario.reference.evaluate(0.0, at, scratch);
    out += "  setpoint:\n    base: {attitude_rpy: " + numberList(at.position.head<3>()) + "}\n";
    out += "    joints: {unit: rad, positions: " + perArmLists(model, at.position, 3) + "}\n";
  }
  const ControllerSettings& c = scenario.controller;
  out += "controller:\n  gains:\n";
  out += gainMatrixYaml("K", c.gains.K, "    ");
  out += gainMatrixYaml("Lambda", c.gains.Lambda, "    ");
  out += std::string("  control_model: ") + controlModelName(c.model_kind) + "\n";
  out += std::string("  base_attitude: ") + (c.attitude_control ? "controlled" : "free") + "\n";
  out += std::string("  feedforward: ") + feedForwardName(c.feedforward) + "\n";
  out += "  period: " + number(c.period) + "\n";
  out += "  model_update_interval: " + number(c.model_update_interval) + "\n";
  out += "  torque_limits: " + limitsYaml(model, c.limits.torque, "torque limits") + "\n";
  out += "  torque_rate_limits: " + limitsYaml(model, c.limits.rate, "torque rate limits") + "\n";
  if (c.shaping.enabled)
    out += "  shaping: {torque_fraction: " + number(c.shaping.torque_fraction) +
           ", intervals: " + std::to_string(c.shaping.intervals) + "}\n";
  const SimulationSettings& sim = scenario.simulation;
  out += "simulation:\n";
  out += "  duration: " + number(sim.duration) + "\n";
  out += std::string("  plant: ") + (sim.plant == PlantKind::FullNonlinear ? "full" : "control_model") + "\n";
  const bool rk4 = sim.integrator == IntegratorKind::RungeKutta4;
  out += std::string("  integrator: ") + (rk4 ? "rk4" : "dormand_prince") + "\n";
  out += "  step: " + number(sim.step) + "\n";
  if (!rk4)
    out += "  tolerances: {relative: " + number(sim.adaptive.relative_tolerance) +
           ", absolute: " + number(sim.adaptive.absolute_tolerance) + "}\n";
  out += "  output_interval: " + number(sim.output_interval) + "\n";
  const AnalysisSettings& a = scenario.analysis;
  out += "analysis:\n";
  out += "  settling_band: " + number(a.settling_band) + "\n";
  out += "  precision: " + number(a.precision) + "\n";
  out += "  sign_change_deadband: " + number(a.sign_change_deadband) + "\n";
  return out;
}

}  // namespace srw
