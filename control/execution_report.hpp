#pragma once
/// @file
/// What an executor run reports, as text: the CSV time history, the summary
/// JSON and the gnuplot script of its plots. srexec writes them; the gain
/// tuner reuses them for its tuned run. No file access here.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "control/simulation.hpp"

namespace srw {

/// The time history, one row per recorded instant (SI units in the column
/// names): time_s; per control coordinate `<name>_rad`, `<name>_rate_rad_s`,
/// `<name>_ref_rad` (what the law tracks: the shaped command when shaping is
/// on, not wrapped), `<name>_error_rad` (the scenario's reference, i.e. the
/// set-point when shaping, minus Theta; attitude wrapped); per actuator `<name>_cmd_Nm`
/// (commanded) and `<name>_Nm` (applied); `V` (1/2 s^T K s, rad^2/s^3);
/// `max_attitude_error_rad` and per arm `<arm>_max_error_rad`; linear
/// momentum, angular momentum about the centre of mass and external angular
/// impulse (x, y, z, inertial); kinetic_energy_J; base position (m).
std::string historyCsv(const Model& model, const SimulationResult& result);

/// The summary (pretty JSON): scenario settings, status, convergence, per
/// coordinate initial/final/peak error and settling time, per actuator peak
/// commanded/applied torque, saturated fraction and sign changes, the
/// Lyapunov function's behaviour, momentum drifts, wall time and real-time
/// factor. `null` where a figure does not apply (no torque limit, never
/// settled, no fixed step); any other non-finite number makes the writer
/// (writeJsonAtomically, core/output_file.hpp) refuse the file (exit 3).
nlohmann::json summaryJson(const Model& model, const Scenario& scenario, const SimulationResult& result);

/// Thresholds of the run-quality flags (a completed run that should not be
/// trusted as a normal one): chatter, more than kChatterSignChangesPerSecond
/// dead-banded sign changes of one actuator's applied torque per simulated
/// second (a bang-bang limit cycle at the control rate; the reference runs
/// stay below 2 per second); a growing error, the largest final |e| over the
/// controlled coordinates above both the largest initial |e| and the
/// settling band (NaN counts as grown).
constexpr double kChatterSignChangesPerSecond = 20.0;

/// The flags raised by a run ("chatter: ...", "error grew: ..."), empty for a
/// normal one. srexec lists them in summary.json (`flags`) and exits 1.
std::vector<std::string> runQualityFlags(const Scenario& scenario, const SimulationResult& result);

/// A plot of the run.
struct PlotFile {
  std::string name;   ///< file name (PNG)
  std::string title;  ///< what it shows
};

/// The plots `plotScript` draws: the paper's figures 2-5 (base attitude,
/// joints 1/3/5 of arm `arm`, base torques, joint torques of `arm`), V(t)
/// and the errors on a log scale.
std::vector<PlotFile> plotFiles(const Model& model, int arm = 0);

/// A gnuplot script (pngcairo) that reads `directory/csv_name` (written by
/// historyCsv) and writes the plotFiles() into `directory`.
std::string plotScript(const Model& model, const Scenario& scenario, const std::string& directory,
                       const std::string& csv_name, int arm = 0);

}  // namespace srw
