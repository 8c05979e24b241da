#pragma once
/// @file
/// What a capture plan reports, in one place for every tool that writes a
/// plan (srplan, srcampaign --sample): the report (report.json: status,
/// message, the inputs, time per stage, grasp sets, sampling, optimiser,
/// trajectory, predicted and executed figures, the comparison with the
/// sampled path and with straight interpolation), the time histories of
/// the plan (history.csv: joints [rad], predicted drift [rad], held-base
/// torque [N m], clearance [m]) and the gnuplot script of its plots.
#include <nlohmann/json.hpp>
#include <string>

#include "planning/capture_planner.hpp"

namespace srw {

/// The inputs a report records besides the plan itself.
struct PlanReportInputs {
  std::string target_file, robot_file, start_file;
  CapturePlannerOptions options;  ///< as planned (mode, margin, seed, planner, budget, grid)
};

/// report.json's content without its `files` list (the writer adds it).
nlohmann::json planReportJson(const Model& model, const CapturePlan& plan, const PlanReportInputs& inputs);

/// history.csv of a plan with a trajectory (one row per sample of
/// plan.plan_samples).
std::string planHistoryCsv(const Model& model, const CapturePlan& plan);

/// The gnuplot script writing joints.png, base_attitude.png,
/// base_torque.png and clearance.png into `directory` from its history.csv.
std::string planPlotScript(const Model& model, const CapturePlan& plan, const std::string& directory, double margin);

/// The PNG files planPlotScript writes.
inline const char* const kPlanPlotFiles[] = {"joints.png", "base_attitude.png", "base_torque.png", "clearance.png"};

}  // namespace srw
