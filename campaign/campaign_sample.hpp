#pragma once
/// @file
/// One sample of a campaign: draw the dispersions, perturb the base case,
/// plan (planning/capture_planner.hpp, as srplan does), execute on the full
/// nonlinear plant with the sensor and actuator errors inside the executor
/// (control/simulation.hpp), verify, and describe it as one JSON record.
///
/// Reproducibility. Sample i draws from std::mt19937_64 seeded with
/// sampleSeed(campaign seed, i) (SplitMix64 of both), in a fixed order, so a
/// record depends on the campaign file and i alone: not on the workers, the
/// ranks or the order. Only `wall_time_s` and a sample over its time
/// budget (wall time, by nature) depend on the machine.
///
/// Record (one JSON object): sample, seed, outcome (success | failure |
/// error | timed_out), reason (empty on success), failed (the criteria that
/// failed: plan, execution_status, clearance, grasp, torque_limits,
/// peak_joint_torque, base_drift, settling), parameters (the dispersions'
/// scalar sizes, for the sensitivities), dispersed (the drawn vectors),
/// figures (every number the summary takes percentiles of; null when not
/// computed), plan / execution (statuses and messages), wall_time_s.
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

#include "campaign/campaign_file.hpp"

namespace srw {

/// SplitMix64 of (seed, index): the seed of sample `index`'s generator.
std::uint64_t sampleSeed(std::uint64_t campaign_seed, std::uint64_t index);

/// What one sample drew (SI units; sizes are the model's).
struct SampleDraw {
  std::uint64_t seed = 0;
  Vec3 target_position_offset = Vec3::Zero();   ///< [m] in I
  Vec3 target_rotation_vector = Vec3::Zero();   ///< [rad] in T
  std::vector<Vec3> handle_offsets;             ///< [m] in T, per handle of the target
  double target_mass_scale = 1.0, target_inertia_scale = 1.0;
  Vec3 start_attitude_offset = Vec3::Zero();    ///< [rad] roll, pitch, yaw
  Vec3 start_angular_velocity = Vec3::Zero();   ///< [rad/s] w_IB_B
  VecX joint_angle_offsets;                     ///< [rad] nj
  SensorActuatorModel sensor_actuator;          ///< noise (and its seed), torque scale, delay
  double control_delay = 0.0;                   ///< [s] drawn (before rounding to periods)
};

/// Draws sample `index` of `campaign` (deterministic).
SampleDraw drawSample(const Campaign& campaign, int index);

/// A sample's results beyond the record, kept when asked (srcampaign
/// --sample writes them out as srplan and srexec would).
struct SampleDetails {
  std::optional<CaptureTarget> target;  ///< the perturbed target (plan modes)
  RobotState plan_start, plant_start;
  std::shared_ptr<CapturePlan> plan;    ///< when planned
  std::optional<Scenario> scenario;     ///< the executed run (with the errors)
  std::optional<SimulationResult> run;  ///< its result, history recorded
};

/// Runs sample `index`; never throws for what happens inside the sample
/// (an exception or the time budget becomes the record's outcome). With
/// `details`, fills it.
nlohmann::json runSample(const Campaign& campaign, int index, SampleDetails* details = nullptr);

/// The record as one line of the records file (compact JSON, through the
/// workbench's guarded writer). A figure that is not finite does not lose
/// the sample: the line is then an `error` record naming the figure.
std::string recordLine(const nlohmann::json& record);

/// The sample's outcome counts as a success.
inline bool recordSucceeded(const nlohmann::json& record) { return record.at("outcome") == "success"; }

}  // namespace srw
