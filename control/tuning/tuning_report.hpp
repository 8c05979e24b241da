#pragma once
/// @file
/// What a tuning run reports, as text (srtune writes the files): the report
/// JSON, the convergence table and the gnuplot script of its plot. The tuned
/// run's own history, summary and plots are the executor's
/// (control/execution_report.hpp).
#include <nlohmann/json.hpp>
#include <string>

#include "control/simulation.hpp"
#include "control/tuning/gain_tuner.hpp"
#include "control/tuning/settling_bound.hpp"
#include "control/tuning/time_optimal.hpp"
#include "control/tuning/tuning_settings.hpp"

namespace srw {

/// The limits the tuned settling time is compared with.
struct TuningBounds {
  SettlingBound per_axis;          ///< a lower bound (settling_bound.hpp)
  TimeOptimalResult time_optimal;  ///< the fastest manoeuvre found (time_optimal.hpp), if attempted
  TimeOptimalCheck time_optimal_check;  ///< how it holds between its nodes
};

/// tuned / per-axis bound (NaN when unavailable).
double boundRatio(const TuningResult& result, const TuningBounds& bounds);

/// The report (pretty JSON, format srw-tuning-report/1): status; settings;
/// parameters with bounds, initial and tuned values; initial vs tuned
/// (settling time, final error and precision, peak torques, saturation
/// fraction, overshoot, sign changes, limits) over the full duration, per
/// case; the search (evaluations, evaluations per second, wall times,
/// budget_limited, per-chain results); the bounds and the ratio tuned/bound.
/// `null` where a figure does not apply (not settled, no bound, no gains);
/// any other non-finite number makes the writer refuse the file (exit 3).
nlohmann::json tuningReportJson(const Model& model, const Scenario& scenario, const TuningSettings& settings,
                             const TuningResult& result, const TuningBounds& bounds);

/// One row per evaluation, chain by chain: chain, index, stage (global /
/// local), objective [s], settling time [s] (empty when not settled),
/// feasible (0/1), the chain's best objective and best feasible settling
/// time so far.
std::string convergenceCsv(const TuningResult& result);

/// A gnuplot script (pngcairo) that reads `directory/csv_name` and writes
/// `directory/png_name`: objective per evaluation and the best so far
/// (log scale), and the best feasible settling time so far, per chain.
std::string convergencePlotScript(const TuningResult& result, const std::string& directory,
                                  const std::string& csv_name, const std::string& png_name);

}  // namespace srw
