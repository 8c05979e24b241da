#include "campaign/campaign_file.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "control/scenario.hpp"
#include "core/input_bounds.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

std::string resolvePath(const std::string& campaign_file, const std::string& path) {
  const std::filesystem::path p(path);
  if (p.is_absolute()) return path;
  return (std::filesystem::path(campaign_file).parent_path() / p).lexically_normal().string();
}

// Standard normal cumulative distribution.
double normalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

const char* campaignModeName(CampaignMode mode) {
  switch (mode) {
    case CampaignMode::PlanAndExecute: return "plan_and_execute";
    case CampaignMode::PlanOnly: return "plan_only";
    case CampaignMode::ExecuteOnly: return "execute_only";
  }
  return "unknown";
}

double Distribution::sample(std::mt19937_64& random) const {
  if (kind == Kind::Uniform) return lower + (upper - lower) * std::uniform_real_distribution<double>(0.0, 1.0)(random);
  if (sigma == 0.0) return mean;
  std::normal_distribution<double> normal(mean, sigma);
  for (;;) {
    const double x = normal(random);
    if (x >= lower && x <= upper) return x;
  }
}

Distribution readDistribution(const YamlField& field, double scale) {
  field.allowOnly({"distribution", "mean", "sigma", "lower", "upper"});
  Distribution d;
  const std::string kind = field["distribution"].string();
  // Every value is bounded so that a perturbed input stays within the
  // loaders' own limits (core/input_bounds.hpp) by a wide factor.
  constexpr double kMaxValue = 1e6;
  auto value = [&](const char* key) { return field[key].numberWithin(-kMaxValue, kMaxValue, "(the key's unit)") * scale; };
  if (kind == "uniform") {
    if (field.has("mean") || field.has("sigma"))
      field.fail("a uniform distribution takes lower and upper only");
    d.kind = Distribution::Kind::Uniform;
    d.lower = value("lower");
    d.upper = value("upper");
    if (!(d.lower <= d.upper)) field["upper"].fail("must not be below lower");
    return d;
  }
  if (kind != "normal") field["distribution"].fail("unknown distribution '" + kind + "' (expected normal or uniform)");
  d.kind = Distribution::Kind::Normal;
  d.mean = field.has("mean") ? value("mean") : 0.0;
  d.sigma = field["sigma"].numberWithin(0.0, kMaxValue, "(the key's unit)") * scale;
  d.lower = field.has("lower") ? value("lower") : d.mean - 3.0 * d.sigma;
  d.upper = field.has("upper") ? value("upper") : d.mean + 3.0 * d.sigma;
  if (!(d.lower <= d.mean && d.mean <= d.upper)) field.fail("the bounds must contain the mean");
  // Rejection sampling must end: the bounds keep at least 1 % of the mass.
  if (d.sigma > 0.0 && normalCdf((d.upper - d.mean) / d.sigma) - normalCdf((d.lower - d.mean) / d.sigma) < 0.01)
    field.fail("the bounds keep less than 1 % of the normal's mass");
  return d;
}

Campaign loadCampaignFile(const std::string& file_name) {
  Campaign campaign;
  campaign.file = file_name;
  {
    std::ifstream in(file_name, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    campaign.text = text.str();
  }
  const YamlField root = loadYamlFile(file_name);
  checkFormat(root, "srw-campaign/1", FormatHeader::Required);
  root.allowOnly({"format", "name", "mode", "samples", "seed", "sample_time_budget", "base", "criteria", "dispersions"});
  campaign.name = root.has("name") ? root["name"].string() : std::filesystem::path(file_name).stem().string();
  const std::string mode = root["mode"].string();
  if (mode == "plan_and_execute") campaign.mode = CampaignMode::PlanAndExecute;
  else if (mode == "plan_only") campaign.mode = CampaignMode::PlanOnly;
  else if (mode == "execute_only") campaign.mode = CampaignMode::ExecuteOnly;
  else root["mode"].fail("unknown mode '" + mode + "' (expected plan_and_execute, plan_only or execute_only)");
  // 1e7 samples of ~1 s is months of one core: beyond it is a typo.
  campaign.samples = root["samples"].integer();
  if (campaign.samples < 1 || campaign.samples > 10000000) root["samples"].fail("must be in [1, 10000000]");
  if (root.has("seed")) {
    const int seed = root["seed"].integer();
    if (seed < 0) root["seed"].fail("must not be negative");
    campaign.seed = static_cast<std::uint64_t>(seed);
  }
  if (root.has("sample_time_budget"))
    campaign.sample_time_budget = root["sample_time_budget"].numberWithin(1e-3, bounds::kMaxDuration, "s");

  const YamlField base = root["base"];
  base.allowOnly({"robot", "start", "target", "scenario", "planner", "execution"});
  const bool plans = campaign.mode != CampaignMode::ExecuteOnly;
  if (plans) {
    for (const char* key : {"scenario"})
      if (base.has(key)) base[key].fail("is for mode execute_only (this campaign plans: give start and target)");
    campaign.robot_file = resolvePath(file_name, base["robot"].string());
    campaign.model = loadRobotFile(campaign.robot_file);
    campaign.start = loadStateFile(campaign.model, resolvePath(file_name, base["start"].string()));
    if (!(campaign.start.u.cwiseAbs().maxCoeff() == 0.0))
      base["start"].fail("the planner starts at rest: give a state with zero velocities (disperse the rate instead)");
    campaign.target_file = resolvePath(file_name, base["target"].string());
    campaign.target = loadCaptureTarget(campaign.model, campaign.target_file);
  } else {
    for (const char* key : {"start", "target", "planner", "execution"})
      if (base.has(key)) base[key].fail("is for the planning modes (execute_only runs base.scenario)");
    LoadedScenario loaded = loadScenarioFile(resolvePath(file_name, base["scenario"].string()));
    campaign.robot_file = loaded.scenario.robot_file;
    if (base.has("robot")) {
      const std::string robot = resolvePath(file_name, base["robot"].string());
      if (std::filesystem::weakly_canonical(robot) != std::filesystem::weakly_canonical(campaign.robot_file))
        base["robot"].fail("differs from the scenario's robot " + campaign.robot_file);
    }
    campaign.model = std::move(loaded.model);
    campaign.start = loaded.scenario.initial_state;
    campaign.scenario = std::move(loaded.scenario);
    if (campaign.scenario->controller.period == 0.0)
      base["scenario"].fail("the scenario's controller.period is 0: noise and delay need a sampled controller");
  }

  CapturePlannerOptions& planner = campaign.planner;
  planner.robot_file = std::filesystem::absolute(campaign.robot_file).lexically_normal().string();
  planner.threads = 1;  // the campaign's workers are the parallelism
  if (auto p = base.optional("planner")) {
    p->allowOnly({"base_mode", "margin", "time_budget", "seed", "planner", "duration"});
    if (auto f = p->optional("base_mode")) {
      const std::string m = f->string();
      if (m != "free" && m != "held") f->fail("expected free or held");
      planner.base_mode = m == "held" ? BaseMode::Held : BaseMode::Free;
    }
    if (auto f = p->optional("margin")) planner.margin = f->numberWithin(0.0, 1.0, "m");
    if (auto f = p->optional("time_budget")) planner.time_budget = f->numberWithin(1e-3, bounds::kMaxDuration, "s");
    if (auto f = p->optional("seed")) {
      const int seed = f->integer();
      if (seed < 1) f->fail("must be positive");
      planner.seed = static_cast<unsigned int>(seed);
    }
    if (auto f = p->optional("planner")) {
      try {
        planner.planner = samplingPlannerFromName(f->string());
      } catch (const std::invalid_argument& error) {
        f->fail(error.what());
      }
    }
    if (auto f = p->optional("duration")) planner.duration = f->numberWithin(0.0, bounds::kMaxDuration, "s");
  }
  if (auto e = base.optional("execution")) {
    e->allowOnly({"period", "settle_time", "position_tolerance", "angle_tolerance_deg"});
    ExecutionOptions& execution = planner.execution;
    if (auto f = e->optional("period")) execution.period = f->numberWithin(bounds::kMinTimeStep, 10.0, "s");
    if (auto f = e->optional("settle_time")) execution.settle_time = f->numberWithin(0.0, bounds::kMaxDuration, "s");
    if (auto f = e->optional("position_tolerance")) execution.position_tolerance = f->numberWithin(0.0, 1.0, "m");
    if (auto f = e->optional("angle_tolerance_deg"))
      execution.angle_tolerance = f->numberWithin(0.0, 180.0, "deg") * kDegree;
  }

  CampaignCriteria& criteria = campaign.criteria;
  criteria.margin = planner.margin;
  if (auto c = root.optional("criteria")) {
    c->allowOnly({"max_base_drift_deg", "max_settling_time", "max_peak_joint_torque", "margin"});
    if (auto f = c->optional("max_base_drift_deg")) criteria.max_base_drift = f->numberWithin(0.0, 360.0, "deg") * kDegree;
    if (auto f = c->optional("max_settling_time"))
      criteria.max_settling_time = f->numberWithin(0.0, bounds::kMaxDuration, "s");
    if (auto f = c->optional("max_peak_joint_torque"))
      criteria.max_peak_joint_torque = f->numberWithin(0.0, 1e9, "N m");
    if (auto f = c->optional("margin")) {
      if (plans) f->fail("is the planner's margin in the planning modes (base.planner.margin)");
      criteria.margin = f->numberWithin(0.0, 1.0, "m");
    }
  }

  Dispersions& d = campaign.dispersions;
  if (auto map = root.optional("dispersions")) {
    map->allowOnly({"target_position_m", "target_attitude_deg", "handle_offset_m", "target_mass_relative",
                    "target_inertia_relative", "start_attitude_deg", "start_attitude_rate_deg_s",
                    "joint_angle_offset_deg", "angle_noise_rad", "rate_noise_rad_s", "torque_scale_error",
                    "control_delay_s"});
    auto read = [&](const char* key, double scale, std::optional<Distribution>& out) {
      if (auto f = map->optional(key)) out = readDistribution(*f, scale);
    };
    read("target_position_m", 1.0, d.target_position);
    read("target_attitude_deg", kDegree, d.target_attitude);
    read("handle_offset_m", 1.0, d.handle_offset);
    read("target_mass_relative", 1.0, d.target_mass);
    read("target_inertia_relative", 1.0, d.target_inertia);
    read("start_attitude_deg", kDegree, d.start_attitude);
    read("start_attitude_rate_deg_s", kDegree, d.start_attitude_rate);
    read("joint_angle_offset_deg", kDegree, d.joint_angle_offset);
    read("torque_scale_error", 1.0, d.torque_scale_error);
    read("control_delay_s", 1.0, d.control_delay);
    if (auto f = map->optional("angle_noise_rad")) d.angle_noise = f->numberWithin(0.0, 1.0, "rad");
    if (auto f = map->optional("rate_noise_rad_s")) d.rate_noise = f->numberWithin(0.0, 10.0, "rad/s");
    if (!plans)
      for (const char* key : {"target_position_m", "target_attitude_deg", "handle_offset_m", "target_mass_relative",
                              "target_inertia_relative"})
        if (map->has(key)) (*map)[key].fail("disperses the target, and an execute_only campaign has none");
    // A relative change must leave a positive mass, inertia and torque.
    auto aboveMinusOne = [&](const char* key, const std::optional<Distribution>& dist) {
      if (dist && !(dist->lower > -1.0)) (*map)[key].fail("the lower bound must be above -1 (a positive quantity)");
    };
    aboveMinusOne("target_mass_relative", d.target_mass);
    aboveMinusOne("target_inertia_relative", d.target_inertia);
    aboveMinusOne("torque_scale_error", d.torque_scale_error);
    if (d.control_delay && !(d.control_delay->lower >= 0.0))
      (*map)["control_delay_s"].fail("a delay must not be negative (lower bound >= 0)");
    if (d.control_delay && d.control_delay->upper > 10.0)
      (*map)["control_delay_s"].fail("delays above 10 s are not a control delay");
  }
  return campaign;
}

}  // namespace srw
