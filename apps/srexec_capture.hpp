#pragma once
// srexec's capture scenarios (format srw-capture-scenario/1): drift,
// capture, detumble. See control/capture_scenario.hpp.
#include <functional>
#include <string>

namespace srw::apps {

/// Runs a capture scenario and writes history.csv, summary.json,
/// scenario.yaml and plots into output_dir (with `view`, view.html too: the
/// robot's motion in 3D with the scenario's target drawn at its pose at the
/// capture). Returns the exit code (0: detumbled, 1: not detumbled or the
/// grasp could not close).
int executeCaptureScenario(const std::string& scenario_file, const std::string& output_dir, bool quiet,
                           const std::function<void(double)>& progress, bool view = false);

}  // namespace srw::apps
