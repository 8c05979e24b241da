// srclear: minimum clearance of a robot configuration or trajectory, per
// category of body pairs, against an optional target. See --help.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "apps/support/app_main.hpp"
#include "collision/target_file.hpp"
#include "collision/trajectory_clearance.hpp"
#include "core/kinematics.hpp"
#include "core/output_file.hpp"
#include "core/robot_file.hpp"
#include "core/state_file.hpp"

namespace {

using namespace srw;
using nlohmann::json;

json toJson(const Vec3& v) { return json::array({v[0], v[1], v[2]}); }

std::pair<std::string, std::string> pairNames(const CollisionModel& cm, int pair) {
  const CollisionPair& p = cm.pairs().at(pair);
  return {cm.objects()[p.first].name, cm.objects()[p.second].name};
}

json minimumJson(const CollisionModel& cm, const SampleMinimum& m, bool trajectory) {
  if (m.distance.pair < 0) return nullptr;
  const auto [a, b] = pairNames(cm, m.distance.pair);
  json j = {{"distance_m", m.distance.distance},
            {"pair", {a, b}},
            {"witness_a_m", toJson(m.distance.p_IA)},
            {"witness_b_m", toJson(m.distance.p_IB)}};
  if (trajectory) {
    j["time_s"] = m.time;
    j["sample"] = m.sample;
  }
  return j;
}

std::string where(const SampleMinimum& m, bool trajectory) {
  if (!trajectory) return "state";
  char text[96];
  std::snprintf(text, sizeof text, "t = %.6g s (sample %d)", m.time, m.sample);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "srclear: minimum clearance between the bodies of a space robot (and a target), per category:\n"
      "arm-arm (two arms), arm-self (one arm, non-adjacent links), arm-base, arm-world (the target),\n"
      "base-world. Distances are signed (negative: penetration depth), in metres.\n"
      "  srclear ROBOT --state STATE [--target TARGET]        one configuration\n"
      "  srclear ROBOT --trajectory CSV [--target TARGET]     every sample, and the motion between\n"
      "      consecutive samples by the continuous motion check (joints linear, base slerp):\n"
      "      certified to stay above margin - resolution, so nothing is missed between samples\n"
      "      (with --state too, the state gives the base pose of samples without base columns)\n"
      "Trajectory CSV: a header with 'time' and one column per joint named after its link\n"
      "('arm1/link1', rad; '_deg' suffix for degrees); the control library's trajectory files work.\n"
      "Exit codes: 0 clear (every pair >= margin), 1 collision or margin violation, 2 bad input,\n"
      "3 internal error."};
  std::string robot_file, state_file, trajectory_file, target_file;
  double margin = 0.0, resolution = 1e-3;
  std::vector<std::string> allowed;
  bool as_json = false;
  app.add_option("robot", robot_file, "robot file (YAML, srw-robot/1)")->required();
  app.add_option("--state", state_file, "state file (YAML, srw-state/1)");
  app.add_option("--trajectory", trajectory_file, "joint trajectory (CSV)");
  app.add_option("--target", target_file, "target file (YAML, srw-target/1)");
  app.add_option("--margin", margin, "required clearance [m] (default 0)");
  app.add_option("--resolution", resolution, "motion check resolution between samples [m] (default 0.001)");
  app.add_option("--allow", allowed, "a pair never checked, as NAME:NAME (e.g. arm1/link7:target; repeatable)");
  app.add_flag("--json", as_json, "print the result as JSON");
  if (const auto exit_code = srw::apps::parseCommandLine(app, argc, argv)) return *exit_code;

  return srw::apps::runApp("srclear", [&] {
    if (state_file.empty() && trajectory_file.empty()) throw std::invalid_argument("give --state or --trajectory");
    if (!(margin >= 0.0) || !std::isfinite(margin)) throw std::invalid_argument("--margin: must be >= 0");
    if (!(resolution > 0.0) || !std::isfinite(resolution)) throw std::invalid_argument("--resolution: must be > 0");
    const Model model = loadRobotFile(robot_file);
    std::vector<WorldObject> world;
    std::string target_name;
    if (!target_file.empty()) {
      const Target target = loadTargetFile(target_file);
      target_name = target.name;
      world.push_back(targetWorldObject(target));
    }
    CollisionModelOptions options;
    for (const std::string& pair : allowed) {
      const auto colon = pair.find(':');
      if (colon == std::string::npos) throw std::invalid_argument("--allow '" + pair + "': expected NAME:NAME");
      options.allowed_pairs.emplace_back(pair.substr(0, colon), pair.substr(colon + 1));
    }
    const CollisionModel cm(model, world, options);
    CollisionData cd(cm);

    const VecX q_default = state_file.empty() ? neutralConfiguration(model) : loadStateFile(model, state_file).q;
    const bool trajectory = !trajectory_file.empty();
    ConfigurationSamples samples;
    if (trajectory) {
      samples = loadTrajectoryCsv(model, trajectory_file, q_default);
    } else {
      samples.time = {0.0};
      samples.q = {q_default};
    }
    TrajectoryClearanceOptions check;
    check.margin = margin;
    check.resolution = resolution;
    check.continuous = trajectory;
    const TrajectoryClearance result = trajectoryClearance(cm, cd, samples, check);
    const bool clear = !result.violation && !result.unresolved;

    if (as_json) {
      json out;
      out["robot"] = model.name;
      out["robot_file"] = robot_file;
      out["target"] = target_file.empty() ? json(nullptr) : json(target_name);
      out["input"] = trajectory ? trajectory_file : state_file;
      out["samples"] = samples.time.size();
      out["margin_m"] = margin;
      out["checked_pairs"] = cm.pairs().size();
      json categories = json::object();
      for (int c = 0; c < kPairCategoryCount; ++c)
        categories[pairCategoryName(static_cast<PairCategory>(c))] = minimumJson(cm, result.by_category[c], trajectory);
      out["categories"] = categories;
      out["minimum"] = minimumJson(cm, result.minimum, trajectory);
      if (trajectory)
        out["continuous"] = {{"checked", true},
                             {"resolution_m", resolution},
                             {"configurations_evaluated", result.motion_steps},
                             {"unresolved", result.unresolved}};
      if (result.violation) {
        const auto [a, b] = pairNames(cm, result.violation_pair.pair);
        out["violation"] = {{"pair", {a, b}},
                            {"distance_m", result.violation_pair.distance},
                            {"time_s", result.violation_time},
                            {"between_samples", result.violation_between_samples},
                            {"segment", result.violation_segment}};
      } else {
        out["violation"] = nullptr;
      }
      out["clear"] = clear;
      std::cout << finiteJsonText(out, "srclear's report") << "\n";
    } else {
      std::printf("srclear: robot %s (%s)%s%s\n", model.name.c_str(), robot_file.c_str(),
                  target_file.empty() ? "" : ", target ", target_file.empty() ? "" : target_name.c_str());
      if (trajectory)
        std::printf("trajectory %s: %zu samples, t = %g .. %g s; the motion between samples checked continuously "
                    "(resolution %g m, %d configurations)\n",
                    trajectory_file.c_str(), samples.time.size(), samples.time.front(), samples.time.back(), resolution,
                    result.motion_steps);
      std::printf("%-11s %13s  %-32s %s\n", "category", "minimum [m]", "pair", "where");
      auto row = [&](const char* name, const SampleMinimum& m) {
        if (m.distance.pair < 0) {
          std::printf("%-11s %13s  %-32s\n", name, "-", "(no pairs)");
          return;
        }
        std::printf("%-11s %13.6f  %-32s %s\n", name, m.distance.distance, cm.pairName(m.distance.pair).c_str(),
                    where(m, trajectory).c_str());
      };
      for (int c = 0; c < kPairCategoryCount; ++c) row(pairCategoryName(static_cast<PairCategory>(c)), result.by_category[c]);
      row("overall", result.minimum);
      if (result.violation) {
        std::printf("VIOLATION: %s at %.6f m (margin %g m) at t = %.6g s%s\n",
                    cm.pairName(result.violation_pair.pair).c_str(), result.violation_pair.distance, margin,
                    result.violation_time,
                    result.violation_between_samples ? " (between samples: found by the motion check)" : "");
      } else if (result.unresolved) {
        std::printf("UNRESOLVED: the motion check between samples reached its step limit\n");
      } else {
        std::printf("clear: every checked pair (%zu) stays at or above the margin %g m%s\n", cm.pairs().size(), margin,
                    trajectory ? " (between samples: at or above margin - resolution)" : "");
      }
    }
    return clear ? srw::apps::kExitOk : srw::apps::kExitOutcome;
  });
}
