#include "core/joint_trajectory.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/csv_table.hpp"
#include "core/input_bounds.hpp"
#include "core/input_error.hpp"

namespace srw {
namespace {

const char* const kRateSuffix = "_rate";
const char* const kAccelerationSuffix = "_acc";
const char* const kBaseNames[3] = {"base_roll", "base_pitch", "base_yaw"};

std::string formatNumber(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

bool endsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() && text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

int JointTrajectory::coordinateIndex(const std::string& name) const {
  for (std::size_t c = 0; c < names.size(); ++c)
    if (names[c] == name) return static_cast<int>(c);
  return -1;
}

void JointTrajectory::evaluate(double t, VecX& position_out, VecX& rate_out, VecX& acceleration_out) const {
  const int n = coordinateCount();
  position_out.resize(n);
  rate_out.resize(n);
  acceleration_out.resize(n);
  if (t <= time.front() || t >= time.back()) {
    position_out = t <= time.front() ? position.row(0).transpose() : position.row(knotCount() - 1).transpose();
    rate_out.setZero();
    acceleration_out.setZero();
    // Exactly at a knot at either end, the knot's own rate and acceleration hold.
    if (t == time.front()) {
      rate_out = rate.row(0).transpose();
      acceleration_out = acceleration.row(0).transpose();
    } else if (t == time.back()) {
      rate_out = rate.row(knotCount() - 1).transpose();
      acceleration_out = acceleration.row(knotCount() - 1).transpose();
    }
    return;
  }
  const auto upper = std::upper_bound(time.begin(), time.end(), t);
  const int k1 = static_cast<int>(upper - time.begin());
  const int k0 = k1 - 1;
  const double h = time[k1] - time[k0];
  const double tau = (t - time[k0]) / h;
  // p(tau) = c0 + c1 tau + ... + c5 tau^5 with p, p', p'' matching both knots
  // (primes: d/dtau, so rates scale by h and accelerations by h^2).
  for (int c = 0; c < n; ++c) {
    const double c0 = position(k0, c);
    const double c1 = rate(k0, c) * h;
    const double c2 = 0.5 * acceleration(k0, c) * h * h;
    const double P = position(k1, c) - c0 - c1 - c2;
    const double V = rate(k1, c) * h - c1 - 2.0 * c2;
    const double A = acceleration(k1, c) * h * h - 2.0 * c2;
    const double c3 = 10.0 * P - 4.0 * V + 0.5 * A;
    const double c4 = -15.0 * P + 7.0 * V - A;
    const double c5 = 6.0 * P - 3.0 * V + 0.5 * A;
    position_out[c] = c0 + tau * (c1 + tau * (c2 + tau * (c3 + tau * (c4 + tau * c5))));
    rate_out[c] = (c1 + tau * (2.0 * c2 + tau * (3.0 * c3 + tau * (4.0 * c4 + tau * 5.0 * c5)))) / h;
    acceleration_out[c] = (2.0 * c2 + tau * (6.0 * c3 + tau * (12.0 * c4 + tau * 20.0 * c5))) / (h * h);
  }
}

void JointTrajectory::validate() const {
  const int n = coordinateCount();
  const int m = knotCount();
  if (n == 0) throw std::invalid_argument("trajectory: no coordinates");
  if (m < 2) throw std::invalid_argument("trajectory: needs at least two knots");
  for (const MatX* matrix : {&position, &rate, &acceleration})
    if (matrix->rows() != m || matrix->cols() != n)
      throw std::invalid_argument("trajectory: knot matrices must be knots x coordinates");
  std::set<std::string> seen;
  for (const std::string& name : names) {
    if (name.empty() || name.find(',') != std::string::npos)
      throw std::invalid_argument("trajectory: coordinate names must be non-empty and without commas");
    if (!seen.insert(name).second) throw std::invalid_argument("trajectory: coordinate '" + name + "' twice");
  }
  for (int k = 0; k < m; ++k) {
    if (!std::isfinite(time[k])) throw std::invalid_argument("trajectory: non-finite time");
    if (k > 0 && !(time[k] > time[k - 1]))
      throw std::invalid_argument("trajectory: time must be strictly increasing (knot " + std::to_string(k) + ")");
  }
  if (!position.allFinite() || !rate.allFinite() || !acceleration.allFinite())
    throw std::invalid_argument("trajectory: non-finite knot values");
}

JointTrajectory parseJointTrajectoryCsv(const std::string& text, const std::string& source) {
  const CsvTable table = parseCsvTable(text, source);
  const std::vector<std::string>& header = table.header.fields;
  std::vector<std::vector<double>> rows;
  std::vector<int> row_lines;
  for (const CsvRow& row : table.rows) {
    std::vector<double> values(row.fields.size());
    for (std::size_t i = 0; i < row.fields.size(); ++i) values[i] = csvNumber(table, row, i);
    rows.push_back(std::move(values));
    row_lines.push_back(row.line);
  }
  if (header.empty()) throw InputError(source, "", "empty trajectory file (no header row)");

  const std::string header_where = table.headerWhere();
  if (header[0] != "time") throw InputError(source, header_where, "the first column must be 'time', got '" + header[0] + "'");
  if ((header.size() - 1) % 3 != 0 || header.size() < 4)
    throw InputError(source, header_where,
                     "after 'time' every coordinate needs three columns <name>, <name>_rate, <name>_acc; got " +
                         std::to_string(header.size() - 1) + " columns");
  JointTrajectory trajectory;
  const int n = static_cast<int>((header.size() - 1) / 3);
  std::set<std::string> seen;
  for (int c = 0; c < n; ++c) {
    const std::string& name = header[1 + 3 * c];
    const std::string& rate = header[2 + 3 * c];
    const std::string& acceleration = header[3 + 3 * c];
    if (name.empty() || endsWith(name, kRateSuffix) || endsWith(name, kAccelerationSuffix))
      throw InputError(source, header_where + ", column " + std::to_string(2 + 3 * c),
                       "expected a coordinate name, got '" + name + "'");
    if (rate != name + kRateSuffix || acceleration != name + kAccelerationSuffix)
      throw InputError(source, header_where + ", coordinate '" + name + "'",
                       "expected the columns '" + name + kRateSuffix + "' and '" + name + kAccelerationSuffix +
                           "' right after it, got '" + rate + "', '" + acceleration + "'");
    if (!seen.insert(name).second)
      throw InputError(source, header_where + ", coordinate '" + name + "'", "appears twice");
    trajectory.names.push_back(name);
  }
  if (rows.size() < 2) throw InputError(source, "", "needs at least two rows of knots, got " + std::to_string(rows.size()));

  const int m = static_cast<int>(rows.size());
  trajectory.time.resize(m);
  trajectory.position.resize(m, n);
  trajectory.rate.resize(m, n);
  trajectory.acceleration.resize(m, n);
  for (int k = 0; k < m; ++k) {
    trajectory.time[k] = rows[k][0];
    if (k > 0 && !(trajectory.time[k] > trajectory.time[k - 1]))
      throw InputError(source, "line " + std::to_string(row_lines[k]) + ", column 'time'",
                       "time must be strictly increasing (" + formatNumber(trajectory.time[k - 1]) + " then " +
                           formatNumber(trajectory.time[k]) + ")");
    const std::string line = "line " + std::to_string(row_lines[k]);
    auto bounded = [&](int column, double limit, const char* unit) {
      const double value = rows[k][column];
      if (!(std::abs(value) <= limit)) {
        char problem[160];
        std::snprintf(problem, sizeof problem, "%g %s is beyond the workbench's limit of %g %s (core/input_bounds.hpp)",
                      value, unit, limit, unit);
        throw InputError(source, line + ", column '" + header[column] + "'", problem);
      }
      return value;
    };
    bounded(0, bounds::kMaxDuration, "s");
    for (int c = 0; c < n; ++c) {
      trajectory.position(k, c) = bounded(1 + 3 * c, bounds::kMaxJointAngle, "rad");
      trajectory.rate(k, c) = bounded(2 + 3 * c, bounds::kMaxAngularRate, "rad/s");
      trajectory.acceleration(k, c) = bounded(3 + 3 * c, bounds::kMaxAngularAcceleration, "rad/s^2");
    }
  }
  return trajectory;
}

JointTrajectory readJointTrajectoryCsv(const std::string& file_name) {
  return parseJointTrajectoryCsv(readInputText(file_name), file_name);
}

std::string formatJointTrajectoryCsv(const JointTrajectory& trajectory) {
  trajectory.validate();
  std::string out = "# srw-trajectory/1: time [s]; per coordinate position [rad], rate [rad/s], acceleration [rad/s^2]\n";
  out += "time";
  for (const std::string& name : trajectory.names) out += "," + name + "," + name + kRateSuffix + "," + name + kAccelerationSuffix;
  out += '\n';
  char buffer[32];
  auto append = [&](double value) {
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    out += buffer;
  };
  for (int k = 0; k < trajectory.knotCount(); ++k) {
    append(trajectory.time[k]);
    for (int c = 0; c < trajectory.coordinateCount(); ++c) {
      out += ',';
      append(trajectory.position(k, c));
      out += ',';
      append(trajectory.rate(k, c));
      out += ',';
      append(trajectory.acceleration(k, c));
    }
    out += '\n';
  }
  return out;
}

std::vector<std::string> controlCoordinateNames(const Model& model) {
  std::vector<std::string> names(kBaseNames, kBaseNames + 3);
  for (int j = 0; j < model.nj; ++j) names.push_back(model.bodies[model.joint_body[j]].name);
  return names;
}

TrajectoryBinding bindTrajectory(const Model& model, const JointTrajectory& trajectory, const std::string& source) {
  const std::vector<std::string> names = controlCoordinateNames(model);
  TrajectoryBinding binding;
  binding.column.assign(names.size(), -1);
  for (std::size_t i = 0; i < names.size(); ++i) binding.column[i] = trajectory.coordinateIndex(names[i]);
  const int base_present = (binding.column[0] >= 0) + (binding.column[1] >= 0) + (binding.column[2] >= 0);
  if (base_present != 0 && base_present != 3)
    throw InputError(source, "header", "give all three of base_roll, base_pitch, base_yaw or none");
  for (std::size_t i = 3; i < names.size(); ++i)
    if (binding.column[i] < 0)
      throw InputError(source, "header",
                       "no columns for the joint '" + names[i] + "' of robot " + model.name +
                           " (every joint needs <name>, <name>_rate, <name>_acc)");
  for (const std::string& name : trajectory.names)
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw InputError(source, "header, coordinate '" + name + "'",
                       "not a control coordinate of robot " + model.name +
                           " (expected base_roll/base_pitch/base_yaw or a link name such as " + names.back() + ")");
  return binding;
}

}  // namespace srw
