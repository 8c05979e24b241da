#include "collision/trajectory_clearance.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <optional>

#include "core/csv_table.hpp"
#include "core/input_bounds.hpp"
#include "core/input_error.hpp"
#include "core/rotation.hpp"

namespace srw {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

// What a column holds.
enum class Kind { Time, Joint, Position, Roll, Quaternion };
struct Column {
  Kind kind;
  int index;     // joint index, axis 0..2, or quaternion component 0..3 (w, x, y, z)
  double scale;  // to SI units / radians
};

}  // namespace

std::vector<std::string> jointColumnNames(const Model& model, int joint) {
  const Body& body = model.bodies.at(model.joint_body.at(joint));
  const std::string& arm = model.arms.at(body.arm).name;
  std::string link = body.name.substr(body.name.find('/') + 1);
  return {body.name, "q_" + arm + "_" + link};
}

ConfigurationSamples loadTrajectoryCsv(const Model& model, const std::string& file_name, const VecX& q_default) {
  if (q_default.size() != model.nq) throw std::invalid_argument("loadTrajectoryCsv: q_default must have size nq");
  const CsvTable table = readCsvTable(file_name);

  std::map<std::string, std::pair<Kind, int>> known;
  known["time"] = {Kind::Time, 0};
  known["t"] = {Kind::Time, 0};
  for (int j = 0; j < model.nj; ++j)
    for (const std::string& name : jointColumnNames(model, j)) known[name] = {Kind::Joint, j};
  const char* axes[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    known[std::string("p_") + axes[i]] = {Kind::Position, i};
    known[std::string("base_") + axes[i]] = {Kind::Position, i};
    known[std::string("base_position_") + axes[i]] = {Kind::Position, i};  // srexec's history.csv
  }
  const char* angles[3] = {"roll", "pitch", "yaw"};
  for (int i = 0; i < 3; ++i) {
    known[angles[i]] = {Kind::Roll, i};
    known[std::string("base_") + angles[i]] = {Kind::Roll, i};
  }
  const char* quaternion[4] = {"quat_w", "quat_x", "quat_y", "quat_z"};
  for (int i = 0; i < 4; ++i) known[quaternion[i]] = {Kind::Quaternion, i};

  const std::vector<std::string>& header = table.header.fields;
  if (header.empty()) throw InputError(file_name, "", "empty file: expected a header row and samples");
  const std::string header_field = table.headerWhere();

  std::vector<std::optional<Column>> columns(header.size());
  std::map<std::pair<Kind, int>, std::string> seen;
  for (std::size_t c = 0; c < header.size(); ++c) {
    std::string name = header[c];
    std::string suffix;
    for (const char* s : {"_deg", "_rad", "_s", "_m"}) {
      const std::string sx(s);
      if (name.size() > sx.size() && name.compare(name.size() - sx.size(), sx.size(), sx) == 0) {
        suffix = sx;
        name = name.substr(0, name.size() - sx.size());
        break;
      }
    }
    const auto found = known.find(name);
    if (found == known.end()) continue;  // another quantity (rates, torques...): not needed here
    const Kind kind = found->second.first;
    const bool angle = kind == Kind::Joint || kind == Kind::Roll;
    const bool unit_ok = suffix.empty() || (angle && (suffix == "_rad" || suffix == "_deg")) ||
                         (kind == Kind::Time && suffix == "_s") || (kind == Kind::Position && suffix == "_m");
    if (!unit_ok)
      throw InputError(file_name, header_field + ", column '" + header[c] + "'", "unit suffix does not fit the quantity");
    if (seen.count(found->second))
      throw InputError(file_name, header_field + ", column '" + header[c] + "'",
                       "duplicate: the same quantity as column '" + seen[found->second] + "'");
    seen[found->second] = header[c];
    columns[c] = Column{kind, found->second.second, suffix == "_deg" ? kDegree : 1.0};
  }
  auto count = [&](Kind kind) {
    int n = 0;
    for (const auto& entry : seen) n += entry.first.first == kind;
    return n;
  };
  if (count(Kind::Time) == 0) throw InputError(file_name, header_field, "missing column 'time'");
  for (int j = 0; j < model.nj; ++j) {
    if (seen.count({Kind::Joint, j})) continue;
    const std::vector<std::string> names = jointColumnNames(model, j);
    throw InputError(file_name, header_field,
                     "missing column for joint " + std::to_string(j) + " (expected '" + names[0] + "' or '" + names[1] +
                         "', optionally with _rad or _deg)");
  }
  const int positions = count(Kind::Position), rolls = count(Kind::Roll), quats = count(Kind::Quaternion);
  if (positions != 0 && positions != 3) throw InputError(file_name, header_field, "base position needs all three columns");
  if (rolls != 0 && rolls != 3) throw InputError(file_name, header_field, "base attitude needs roll, pitch and yaw");
  if (quats != 0 && quats != 4) throw InputError(file_name, header_field, "base attitude needs quat_w, quat_x, quat_y, quat_z");
  if (rolls && quats) throw InputError(file_name, header_field, "give roll/pitch/yaw or a quaternion, not both");

  ConfigurationSamples samples;
  for (const CsvRow& row : table.rows) {
    const std::vector<std::string>& fields = row.fields;
    const std::string where = "line " + std::to_string(row.line);
    VecX q = q_default;
    double time = 0.0;
    Vec3 rpy = Vec3::Zero();
    Eigen::Vector4d quat = Eigen::Vector4d::Zero();
    for (std::size_t c = 0; c < fields.size(); ++c) {
      if (!columns[c]) continue;
      const double value = csvNumber(table, row, c);
      const Column& column = *columns[c];
      const double v = value * column.scale;
      // The limits of core/input_bounds.hpp, in SI units (FCL's distance
      // queries lose all precision far beyond them).
      const double limit = column.kind == Kind::Time       ? bounds::kMaxDuration
                           : column.kind == Kind::Position ? bounds::kMaxPosition
                           : column.kind == Kind::Quaternion ? 1e150
                                                             : bounds::kMaxJointAngle;
      if (!(std::abs(v) <= limit))
        throw InputError(file_name, where + ", column '" + header[c] + "'",
                         fields[c] + " is beyond the workbench's limit of " + std::to_string(limit) +
                             " (SI units; core/input_bounds.hpp)");
      switch (column.kind) {
        case Kind::Time: time = v; break;
        case Kind::Joint: q[7 + column.index] = v; break;
        case Kind::Position: q[column.index] = v; break;
        case Kind::Roll: rpy[column.index] = v; break;
        case Kind::Quaternion: quat[column.index] = v; break;
      }
    }
    if (rolls) q.segment<4>(3) = quaternionFromRotation(rotationFromRollPitchYaw(rpy));
    if (quats) {
      if (!(quat.stableNorm() > 1e-12)) throw InputError(file_name, where, "zero base quaternion");
      q.segment<4>(3) = quat.stableNormalized();
    }
    if (!samples.time.empty() && !(time > samples.time.back()))
      throw InputError(file_name, where + ", column 'time'",
                       "time must increase strictly (" + std::to_string(time) + " after " +
                           std::to_string(samples.time.back()) + ")");
    samples.time.push_back(time);
    samples.q.push_back(q);
  }
  if (samples.time.empty()) throw InputError(file_name, "", "no samples after the header");
  return samples;
}

TrajectoryClearance trajectoryClearance(const CollisionModel& cm, CollisionData& cd,
                                        const ConfigurationSamples& samples,
                                        const TrajectoryClearanceOptions& options) {
  if (samples.q.size() != samples.time.size())
    throw std::invalid_argument("trajectoryClearance: as many times as configurations needed");
  TrajectoryClearance result;
  MotionCheckOptions motion;
  motion.margin = options.margin;
  motion.resolution = options.resolution;
  auto record = [](SampleMinimum& slot, const PairDistance& d, int k, double t) {
    if (d.pair >= 0 && d.distance < slot.distance.distance) slot = {d, k, t};
  };
  const int n = static_cast<int>(samples.q.size());
  for (int k = 0; k < n; ++k) {
    const ClearanceResult r = clearance(cm, cd, samples.q[k]);
    record(result.minimum, r.minimum, k, samples.time[k]);
    for (int c = 0; c < kPairCategoryCount; ++c) record(result.by_category[c], r.by_category[c], k, samples.time[k]);
    if (!result.violation && r.minimum.pair >= 0 && r.minimum.distance < options.margin) {
      result.violation = true;
      result.violation_segment = k;
      result.violation_time = samples.time[k];
      result.violation_pair = r.minimum;
    }
    if (options.continuous && !result.violation && k + 1 < n) {
      const MotionCheckResult m = checkMotion(cm, cd, samples.q[k], samples.q[k + 1], motion);
      result.motion_steps += m.steps;
      if (m.status == MotionStatus::StepLimit) result.unresolved = true;
      if (m.status == MotionStatus::Collision) {
        result.violation = true;
        result.violation_between_samples = m.s > 0.0;
        result.violation_segment = k;
        result.violation_time = samples.time[k] + m.s * (samples.time[k + 1] - samples.time[k]);
        result.violation_pair = m.violation;
      }
    }
  }
  return result;
}

}  // namespace srw
