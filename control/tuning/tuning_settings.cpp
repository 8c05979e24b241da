#include "control/tuning/tuning_settings.hpp"

#include <algorithm>
#include <cmath>

namespace srw {
namespace {

GainFreedom readFreedom(const YamlField& field, bool fixed_allowed) {
  const std::string value = field.string();
  if (value == "uniform") return GainFreedom::Uniform;
  if (value == "grouped") return GainFreedom::Grouped;
  if (value == "independent") return GainFreedom::Independent;
  if (value == "fixed" && fixed_allowed) return GainFreedom::Fixed;
  field.fail("unknown value '" + value + "' (expected one of: " + (fixed_allowed ? "fixed, " : "") +
             "uniform, grouped, independent)");
}

void readBounds(const YamlField& field, double& lower, double& upper) {
  const std::vector<double> v = field.numbers(2);
  lower = v[0];
  upper = v[1];
}

std::string join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

const char* gainFreedomName(GainFreedom freedom) {
  switch (freedom) {
    case GainFreedom::Fixed: return "fixed";
    case GainFreedom::Uniform: return "uniform";
    case GainFreedom::Grouped: return "grouped";
    case GainFreedom::Independent: return "independent";
  }
  return "unknown";
}

const std::vector<std::string>& globalAlgorithmNames() {
  static const std::vector<std::string> names = {"GN_DIRECT_L", "GN_CRS2_LM", "GN_ISRES", "none"};
  return names;
}

const std::vector<std::string>& localAlgorithmNames() {
  static const std::vector<std::string> names = {"LN_BOBYQA", "LN_SBPLX", "LN_COBYLA", "none"};
  return names;
}

void validateTuningSettings(const Model& model, const TuningSettings& s) {
  auto bounds = [](const char* field, double lower, double upper) {
    if (!(lower > 0.0) || !std::isfinite(lower) || !(upper > 0.0) || !std::isfinite(upper))
      throw TuningSettingsError(field, "bounds must be positive and finite (they are searched on a log scale)");
    if (!(lower < upper)) throw TuningSettingsError(field, "lower bound must be below the upper bound");
  };
  if (s.K == GainFreedom::Fixed && s.Lambda == GainFreedom::Fixed && !s.tune_shaping)
    throw TuningSettingsError("parameters", "nothing to tune: K, Lambda and shaping are all fixed");
  if (s.K != GainFreedom::Fixed) bounds("bounds.K", s.K_lower, s.K_upper);
  if (s.Lambda != GainFreedom::Fixed) bounds("bounds.Lambda", s.Lambda_lower, s.Lambda_upper);
  if (s.tune_shaping) {
    bounds("bounds.torque_fraction", s.torque_fraction_lower, s.torque_fraction_upper);
    if (s.torque_fraction_upper > 1.0)
      throw TuningSettingsError("bounds.torque_fraction", "a share of each torque limit: at most 1");
  }
  if (s.settling_band && !(*s.settling_band > 0.0))
    throw TuningSettingsError("objective.settling_band", "must be positive");
  if (s.precision && !(*s.precision > 0.0)) throw TuningSettingsError("objective.precision", "must be positive");
  if (s.evaluation_duration && !(*s.evaluation_duration > 0.0))
    throw TuningSettingsError("objective.evaluation_duration", "must be positive");
  if (!(s.overshoot_limit >= 0.0)) throw TuningSettingsError("objective.overshoot_limit", "must not be negative");
  if (s.chatter_limit < 0) throw TuningSettingsError("objective.chatter_limit", "must not be negative");
  const auto& global = globalAlgorithmNames();
  if (std::find(global.begin(), global.end(), s.global_algorithm) == global.end())
    throw TuningSettingsError("search.global",
                              "unknown algorithm '" + s.global_algorithm + "' (expected one of: " + join(global) + ")");
  const auto& local = localAlgorithmNames();
  if (std::find(local.begin(), local.end(), s.local_algorithm) == local.end())
    throw TuningSettingsError("search.local",
                              "unknown algorithm '" + s.local_algorithm + "' (expected one of: " + join(local) + ")");
  if (s.global_algorithm == "none" && s.local_algorithm == "none")
    throw TuningSettingsError("search", "give a global or a local algorithm (both are 'none')");
  if (!(s.global_fraction >= 0.0 && s.global_fraction <= 1.0))
    throw TuningSettingsError("search.global_fraction", "must be in [0, 1]");
  if (s.max_evaluations < 1) throw TuningSettingsError("search.max_evaluations", "must be at least 1");
  if (!(s.max_wall_time > 0.0)) throw TuningSettingsError("search.max_wall_time", "must be positive");
  // A budget is what keeps a search from running forever: at most a day.
  if (!(s.max_wall_time <= 86400.0))
    throw TuningSettingsError("search.max_wall_time", "at most 86400 s (a day); got " + std::to_string(s.max_wall_time));
  if (s.threads < 1 || s.threads > 64) throw TuningSettingsError("search.threads", "must be in [1, 64]");
  if (s.max_evaluations < s.threads)
    throw TuningSettingsError("search.max_evaluations", "must be at least one per thread");
  for (std::size_t i = 0; i < s.initial_states.size(); ++i) {
    const RobotState& state = s.initial_states[i];
    if (state.q.size() != model.nq || state.u.size() != model.nv || !state.q.allFinite() || !state.u.allFinite())
      throw TuningSettingsError("robust.initial_states[" + std::to_string(i) + "]",
                                "expected a finite state of the robot's size");
  }
  if (s.dispersion.count < 0) throw TuningSettingsError("robust.dispersion.count", "must not be negative");
  if (!(s.dispersion.attitude_deg >= 0.0) || !(s.dispersion.joints_deg >= 0.0))
    throw TuningSettingsError("robust.dispersion", "spreads must not be negative");
  if (!s.include_nominal && s.initial_states.empty() && s.dispersion.count == 0)
    throw TuningSettingsError("robust.nominal", "no initial condition left to tune on");
  if (s.bound_nodes < 4 || s.bound_nodes > 400) throw TuningSettingsError("bound.nodes", "must be in [4, 400]");
  if (!(s.bound_max_wall_time > 0.0 && s.bound_max_wall_time <= 86400.0))
    throw TuningSettingsError("bound.max_wall_time", "must be positive and at most 86400 s (a day)");
}

TuningSettings readTuningSettings(const Model& model, const YamlField& root) {
  TuningSettings s;
  if (!root.node().IsMap()) root.fail("expected a map (srw-tuning/1)");
  root.allowOnly({"format", "description", "parameters", "bounds", "objective", "search", "robust", "bound"});
  checkFormat(root, "srw-tuning/1", FormatHeader::Optional);
  if (auto parameters = root.optional("parameters")) {
    parameters->allowOnly({"K", "Lambda", "shaping"});
    if (auto k = parameters->optional("K")) s.K = readFreedom(*k, true);
    if (auto lambda = parameters->optional("Lambda")) s.Lambda = readFreedom(*lambda, true);
    if (auto shaping = parameters->optional("shaping")) {
      const std::string value = shaping->string();
      if (value != "fixed" && value != "tuned") shaping->fail("unknown value '" + value + "' (expected fixed or tuned)");
      s.tune_shaping = value == "tuned";
    }
  }
  if (auto bounds = root.optional("bounds")) {
    bounds->allowOnly({"K", "Lambda", "torque_fraction"});
    if (auto k = bounds->optional("K")) readBounds(*k, s.K_lower, s.K_upper);
    if (auto lambda = bounds->optional("Lambda")) readBounds(*lambda, s.Lambda_lower, s.Lambda_upper);
    if (auto fraction = bounds->optional("torque_fraction"))
      readBounds(*fraction, s.torque_fraction_lower, s.torque_fraction_upper);
  }
  if (auto objective = root.optional("objective")) {
    objective->allowOnly({"settling_band", "precision", "evaluation_duration", "overshoot_limit", "chatter_limit"});
    if (auto band = objective->optional("settling_band")) s.settling_band = band->positiveNumber();
    if (auto precision = objective->optional("precision")) s.precision = precision->positiveNumber();
    if (auto duration = objective->optional("evaluation_duration"))
      if (!(duration->node().IsScalar() && duration->node().Scalar() == "auto"))
        s.evaluation_duration = duration->positiveNumber();
    if (auto overshoot = objective->optional("overshoot_limit")) s.overshoot_limit = overshoot->nonNegativeNumber();
    if (auto chatter = objective->optional("chatter_limit")) {
      s.chatter_limit = chatter->integer();
      if (s.chatter_limit < 0) chatter->fail("must not be negative");
    }
  }
  if (auto search = root.optional("search")) {
    search->allowOnly({"global", "local", "global_fraction", "max_evaluations", "max_wall_time", "threads", "seed"});
    if (auto global = search->optional("global")) s.global_algorithm = global->string();
    if (auto local = search->optional("local")) s.local_algorithm = local->string();
    if (auto fraction = search->optional("global_fraction")) s.global_fraction = fraction->nonNegativeNumber();
    if (auto evaluations = search->optional("max_evaluations")) s.max_evaluations = evaluations->integer();
    if (auto wall = search->optional("max_wall_time")) s.max_wall_time = wall->positiveNumber();
    if (auto threads = search->optional("threads")) s.threads = threads->integer();
    if (auto seed = search->optional("seed")) {
      const int value = seed->integer();
      if (value < 0) seed->fail("must not be negative");
      s.seed = static_cast<unsigned>(value);
    }
  }
  if (auto robust = root.optional("robust")) {
    robust->allowOnly({"nominal", "initial_states", "dispersion"});
    if (auto nominal = robust->optional("nominal")) s.include_nominal = nominal->boolean();
    if (auto states = robust->optional("initial_states")) {
      for (std::size_t i = 0; i < states->size(); ++i) {
        const YamlField state = states->at(i);
        if (!state.node().IsMap()) state.fail("expected a state map with 'base' and/or 'joints'");
        state.allowOnly({"base", "joints"});
        s.initial_states.push_back(readRobotState(model, state));
      }
    }
    if (auto dispersion = robust->optional("dispersion")) {
      dispersion->allowOnly({"count", "attitude_deg", "joints_deg", "seed"});
      if (auto count = dispersion->optional("count")) s.dispersion.count = count->integer();
      if (auto attitude = dispersion->optional("attitude_deg")) s.dispersion.attitude_deg = attitude->nonNegativeNumber();
      if (auto joints = dispersion->optional("joints_deg")) s.dispersion.joints_deg = joints->nonNegativeNumber();
      if (auto seed = dispersion->optional("seed")) {
        const int value = seed->integer();
        if (value < 0) seed->fail("must not be negative");
        s.dispersion.seed = static_cast<unsigned>(value);
      }
    }
  }
  if (auto bound = root.optional("bound")) {
    bound->allowOnly({"time_optimal", "nodes", "max_wall_time"});
    if (auto time_optimal = bound->optional("time_optimal")) s.time_optimal_bound = time_optimal->boolean();
    if (auto nodes = bound->optional("nodes")) s.bound_nodes = nodes->integer();
    if (auto wall = bound->optional("max_wall_time")) s.bound_max_wall_time = wall->positiveNumber();
  }
  try {
    validateTuningSettings(model, s);
  } catch (const InputError& error) {
    throw error.inFile(root.file(), root.path().empty() ? "" : root.path() + ".");
  }
  return s;
}

TuningSettings loadTuningFile(const Model& model, const std::string& file_name) {
  return readTuningSettings(model, loadYamlFile(file_name));
}

std::optional<TuningSettings> loadScenarioTuningSection(const Model& model, const std::string& scenario_file) {
  const YamlField root = loadYamlFile(scenario_file);
  if (auto section = root.optional("tuning")) return readTuningSettings(model, *section);
  return std::nullopt;
}

}  // namespace srw
