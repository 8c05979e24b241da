#pragma once
// A battery of capture targets nobody tuned the planner to, and their
// feasibility classes established without the planner.
//
// Generator (seeded; the generator is passed in). Each case is a 1 m,
// 800 kg cube (edge 0.8-1.2 m in a fifth of the cases) somewhere in front of
// the base's +x face, from well inside the arms' reach to beyond its edge
// (centre x 2.85-3.55 m, a third 3.55-4.1 m; y and z within +-0.3 m), turned by nothing, by yaw
// 30 deg, by roll 45 deg or by up to 25 deg about every axis; one handle per
// arm, on the face whose outward normal is closest to that arm's mount
// direction (the natural face, 70 %), on the face toward the robot (15 %), on
// any face (15 %), or (15 % of the handles) on the edge between the natural
// face and the one toward the robot; a point within 0.2 of the face's
// half-edge from half-way toward the robot (edges: anywhere along it), flush
// (8 %), 0.05 m (30 %) or 0.1 m proud, the approach into the face (edges:
// along the bisector), tool_x along the in-plane direction away from the
// robot or at one of four right angles, plus up to 20 deg; standoff 0.15 m. The start is the paper's
// stowed posture at the paper's attitude, at zero attitude, or at an
// attitude of up to 15 deg about each axis.
//
// Classes, from the geometry and core's kinematics alone (no planner code):
// - Penetrating: at some handle the tool's capsule, placed by the grasp
//   frame alone, sinks more than 1 mm into the cube (geometry.hpp's
//   closed-form capsule-box distance).
// - ProvenUnreachable: for some handle, the distance from the arm's first
//   joint to the handle's point exceeds the longest the chain can be (the
//   sum of its joint offsets and the tool point) plus the most the base can
//   recoil (every arm's mass carried across twice its reach, over the
//   total mass): no posture gets there.
// - Reachable: for every handle an independent inverse kinematics (Newton
//   steps on a finite-difference Jacobian of core's toolPose, the base
//   re-placed by core's centre of mass, random restarts from the passed
//   generator) attains the grasp frame to 1e-8.
// - GoalFeasible (within Reachable): some combination of those postures
//   (one per arm, every arm at once, the base re-placed) is clear by the
//   margin at the grasp (the tools may touch the cube) with clear pre-grasps.
// - Undetermined: none of the above (neither proven unreachable nor reached).
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "collision/clearance.hpp"
#include "collision/geometry.hpp"
#include "core/kinematics.hpp"
#include "core/rotation.hpp"
#include "core/state_file.hpp"
#include "planning/capture_target.hpp"

namespace srw::testing {

struct BatteryCase {
  std::string description;
  CaptureTarget target;
  RobotState start;
};

inline Mat3 rotationFromRollPitchYawDeg(double roll, double pitch, double yaw) {
  const double d = 3.14159265358979323846 / 180.0;
  return (Eigen::AngleAxisd(yaw * d, Vec3::UnitZ()) * Eigen::AngleAxisd(pitch * d, Vec3::UnitY()) *
          Eigen::AngleAxisd(roll * d, Vec3::UnitX()))
      .toRotationMatrix();
}

/// `count` cases for a robot whose arms are mounted on the base's +x face
/// (the reference robot), with `stowed` its start joints.
inline std::vector<BatteryCase> captureBattery(const Model& model, const VecX& stowed_joints, std::mt19937& rng,
                                               int count) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double a, double b) { return a + (b - a) * unit(rng); };
  std::vector<BatteryCase> cases;
  const Vec3 faces[6] = {Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(), -Vec3::UnitY(), Vec3::UnitZ(), -Vec3::UnitZ()};
  const char* face_names[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  for (int c = 0; c < count; ++c) {
    BatteryCase bc;
    CaptureTarget& t = bc.target;
    const double edge = unit(rng) < 0.2 ? uniform(0.8, 1.2) : 1.0;
    t.geometry.name = "target";
    t.geometry.box_size = Vec3::Constant(edge);
    // Most within reach, a third toward and beyond its edge.
    const double x = unit(rng) < 0.7 ? uniform(2.85, 3.55) : uniform(3.55, 4.1);
    const Vec3 centre(x, uniform(-0.3, 0.3), uniform(-0.3, 0.3));
    Mat3 R_IT = Mat3::Identity();
    const double turn = unit(rng);
    std::string turned = "unturned";
    if (turn < 0.25) {
    } else if (turn < 0.45) {
      R_IT = rotationFromRollPitchYawDeg(0, 0, 30);
      turned = "yaw 30";
    } else if (turn < 0.65) {
      R_IT = rotationFromRollPitchYawDeg(45, 0, 0);
      turned = "roll 45";
    } else {
      const double r = uniform(-25, 25), p = uniform(-25, 25), y = uniform(-25, 25);
      R_IT = rotationFromRollPitchYawDeg(r, p, y);
      turned = "rpy " + std::to_string(int(r)) + "/" + std::to_string(int(p)) + "/" + std::to_string(int(y));
    }
    t.geometry.X_IT.setIdentity();
    t.geometry.X_IT.linear() = R_IT;
    t.geometry.X_IT.translation() = centre;
    t.mass = 800.0 * std::pow(edge, 3);
    t.I_Cm_T = Mat3::Identity() * t.mass * edge * edge / 6.0;
    std::string handles_text;
    for (std::size_t a = 0; a < model.arms.size(); ++a) {
      const Arm& arm = model.arms[a];
      const Body& first = model.bodies[arm.bodies.front()];
      // The arm's mount direction: its mount's offset from the base's x axis.
      Vec3 mount_direction(0.0, first.p_PJ.y(), first.p_PJ.z());
      if (mount_direction.norm() < 1e-9) mount_direction = Vec3::UnitZ();
      mount_direction.normalize();
      int natural = 0, toward = 0;
      double best_natural = -2.0, best_toward = -2.0;
      for (int f = 0; f < 6; ++f) {
        const Vec3 n_I = R_IT * faces[f];
        if (n_I.dot(mount_direction) > best_natural) best_natural = n_I.dot(mount_direction), natural = f;
        if (-n_I.x() > best_toward) best_toward = -n_I.x(), toward = f;
      }
      const double pick = unit(rng);
      const int face = pick < 0.7 ? natural : pick < 0.85 ? toward : static_cast<int>(unit(rng) * 6) % 6;
      const bool on_edge = unit(rng) < 0.15 && face != toward && natural != toward;
      const double proud_pick = unit(rng);
      const double proud = proud_pick < 0.08 ? 0.0 : proud_pick < 0.38 ? 0.05 : 0.1;
      const Vec3 n = faces[face];
      Handle h;
      h.arm = static_cast<int>(a);
      h.arm_name = arm.name;
      h.standoff = 0.15;
      Vec3 t1 = n.unitOrthogonal(), t2 = n.cross(t1);
      if (on_edge) {
        const Vec3 m = faces[toward];
        const Vec3 bisector = (n + m).normalized();
        const Vec3 along = n.cross(m).normalized();
        h.p_TG = 0.5 * edge * (n + m) + proud * bisector + uniform(-0.4, 0.4) * 0.5 * edge * along;
        h.approach_T = -bisector;
        t1 = along;
        t2 = bisector.cross(along);
      } else {
        // Within 0.2 of the half-edge of a point half-way from the face's
        // centre toward the robot (where the arms come from).
        Vec3 toward_robot = -(R_IT.transpose() * Vec3::UnitX());
        toward_robot -= toward_robot.dot(n) * n;
        if (toward_robot.norm() > 1e-6) toward_robot.normalize();
        h.p_TG = (0.5 * edge + proud) * n + 0.5 * 0.5 * edge * toward_robot +
                 uniform(-0.2, 0.2) * 0.5 * edge * t1 + uniform(-0.2, 0.2) * 0.5 * edge * t2;
        h.approach_T = -n;
      }
      // tool_x: half the time along the in-plane direction away from the
      // robot (the arm's own direction, as in capture_reference.yaml), else
      // at one of four right angles; up to 20 deg off either way.
      Vec3 away = R_IT.transpose() * Vec3::UnitX();
      away -= away.dot(h.approach_T) * h.approach_T;
      const double base_angle = unit(rng) < 0.5 && away.norm() > 1e-3
                                    ? std::atan2(away.dot(t2), away.dot(t1))
                                    : (static_cast<int>(unit(rng) * 4) % 4) * 1.5707963267948966;
      const double angle = base_angle + uniform(-0.35, 0.35);
      const Vec3 tool_x = std::cos(angle) * t1 + std::sin(angle) * t2;
      const Vec3 z = -h.approach_T;
      const Vec3 x = (tool_x - tool_x.dot(z) * z).normalized();
      h.R_TG.col(0) = x;
      h.R_TG.col(1) = z.cross(x);
      h.R_TG.col(2) = z;
      t.handles.push_back(h);
      handles_text += std::string(a ? ", " : "") + arm.name + (on_edge ? " edge " : " face ") + face_names[face] +
                      " proud " + std::to_string(proud).substr(0, 4);
    }
    // The start: the stowed joints at the paper's, zero or a random attitude.
    const double start_pick = unit(rng);
    Vec3 rpy_deg(2, 3, 2);
    if (start_pick < 0.3) rpy_deg.setZero();
    else if (start_pick > 0.6) rpy_deg = Vec3(uniform(-15, 15), uniform(-15, 15), uniform(-15, 15));
    bc.start.q = VecX::Zero(model.nq);
    const Eigen::Quaterniond quat(rotationFromRollPitchYawDeg(rpy_deg[0], rpy_deg[1], rpy_deg[2]));
    bc.start.q.segment<4>(3) << quat.w(), quat.x(), quat.y(), quat.z();
    bc.start.q.tail(model.nj) = stowed_joints;
    bc.start.u = VecX::Zero(model.nv);
    char text[160];
    std::snprintf(text, sizeof text, "case %d: cube %.2f m at (%.2f, %.2f, %.2f), %s; start rpy (%.1f, %.1f, %.1f) deg; ",
                  c, edge, centre.x(), centre.y(), centre.z(), turned.c_str(), rpy_deg[0], rpy_deg[1], rpy_deg[2]);
    bc.description = text + handles_text;
    cases.push_back(std::move(bc));
  }
  return cases;
}

enum class FeasibilityClass { Penetrating, ProvenUnreachable, GoalFeasible, ReachableGoalUnknown, Undetermined };

inline const char* feasibilityClassName(FeasibilityClass c) {
  switch (c) {
    case FeasibilityClass::Penetrating: return "penetrating";
    case FeasibilityClass::ProvenUnreachable: return "proven_unreachable";
    case FeasibilityClass::GoalFeasible: return "goal_feasible";
    case FeasibilityClass::ReachableGoalUnknown: return "reachable_goal_unknown";
    case FeasibilityClass::Undetermined: return "undetermined";
  }
  return "?";
}

struct Feasibility {
  FeasibilityClass klass = FeasibilityClass::Undetermined;
  int arm = -1;                  ///< the arm that decides a Penetrating or ProvenUnreachable class
  double unreachable_lower_bound = 0.0;  ///< [m] ProvenUnreachable: the tool point stays at least this far
  double penetration = 0.0;      ///< [m] Penetrating: depth
};

/// The base can move at most this far from where the start puts it while the
/// centre of mass stays: every arm's mass carried across twice its reach.
inline double baseRecoilBound(const Model& model) {
  double moved = 0.0;
  for (const Arm& arm : model.arms) {
    double mass = 0.0, reach = arm.p_LTool.norm();
    for (int b : arm.bodies) {
      mass += model.bodies[b].mass;
      reach += model.bodies[b].p_PJ.norm();
    }
    reach -= model.bodies[arm.bodies.front()].p_PJ.norm();  // the mount offset is not a lever
    moved += mass * 2.0 * reach;
  }
  return moved / model.total_mass;
}

/// The longest distance from an arm's first joint to its tool point.
inline double armReach(const Model& model, int arm) {
  const Arm& a = model.arms[arm];
  double reach = a.p_LTool.norm();
  for (std::size_t i = 1; i < a.bodies.size(); ++i) reach += model.bodies[a.bodies[i]].p_PJ.norm();
  return reach;
}

/// Position of an arm's first joint at configuration q (core kinematics).
inline Vec3 firstJointPosition(const Model& model, Data& data, int arm, const VecX& q) {
  forwardKinematics(model, data, q);
  return data.p_IL[model.arms[arm].bodies.front()];
}

/// q with the given joints and attitude whose system centre of mass is c_I
/// (core's centerOfMass, fixed-point on the base position).
inline VecX placedConfiguration(const Model& model, Data& data, const VecX& q_attitude, const VecX& joints,
                                const Vec3& c_I) {
  VecX q = q_attitude;
  q.tail(model.nj) = joints;
  for (int pass = 0; pass < 50; ++pass) {
    forwardKinematics(model, data, q);
    const Vec3 shift = c_I - centerOfMass(model, data);
    q.head<3>() += shift;
    if (shift.norm() < 1e-13) break;
  }
  return q;
}

inline Vec6 graspError(const Model& model, Data& data, int arm, const Eigen::Isometry3d& X_IG, const VecX& q) {
  forwardKinematics(model, data, q);
  const Eigen::Isometry3d X = toolPose(model, data, arm);
  Vec6 e;
  e.head<3>() = X_IG.translation() - X.translation();
  const Eigen::AngleAxisd aa(X_IG.linear() * X.linear().transpose());
  e.tail<3>() = aa.angle() * aa.axis();
  return e;
}

/// Independent inverse kinematics of one arm: Newton steps (damped pseudo-
/// inverse) on a central-difference Jacobian, the base re-placed at every
/// evaluation. Returns true with `joints` (size nj) on success.
inline bool independentIk(const Model& model, Data& data, int arm, const Eigen::Isometry3d& X_IG, const VecX& q_start,
                          const Vec3& c_I, VecX& joints) {
  const Arm& a = model.arms[arm];
  const int n = static_cast<int>(a.bodies.size());
  for (int iteration = 0; iteration < 80; ++iteration) {
    const VecX q = placedConfiguration(model, data, q_start, joints, c_I);
    const Vec6 e = graspError(model, data, arm, X_IG, q);
    if (e.head<3>().norm() < 1e-9 && e.tail<3>().norm() < 1e-9) return true;
    MatX J(6, n);
    const double h = 1e-6;
    for (int i = 0; i < n; ++i) {
      VecX plus = joints, minus = joints;
      plus[a.first_joint + i] += h;
      minus[a.first_joint + i] -= h;
      J.col(i) = (graspError(model, data, arm, X_IG, placedConfiguration(model, data, q_start, minus, c_I)) -
                  graspError(model, data, arm, X_IG, placedConfiguration(model, data, q_start, plus, c_I))) /
                 (2 * h);
    }
    const VecX step = J.transpose() * (J * J.transpose() + 1e-6 * MatX::Identity(6, 6)).lu().solve(e);
    const double scale = std::min(1.0, 0.5 / std::max(step.cwiseAbs().maxCoeff(), 1e-300));
    joints.segment(a.first_joint, n) += scale * step;
    for (int i = 0; i < n; ++i) joints[a.first_joint + i] = std::remainder(joints[a.first_joint + i], 2 * 3.14159265358979323846);
  }
  return false;
}

/// The least distance from arm `arm`'s tool point to p_I this test code
/// finds: `samples` random postures (the other arms as in q_start, the base
/// placed by the centre of mass), the best `refined` of them improved by
/// damped Newton steps on the position. An upper bound on the true least.
inline double leastToolDistance(const Model& model, int arm, const Vec3& p_I, const VecX& q_start, int samples,
                                int refined, std::mt19937& rng) {
  Data data(model);
  forwardKinematics(model, data, q_start);
  const Vec3 c_I = centerOfMass(model, data);
  const Arm& a = model.arms[arm];
  const int n = static_cast<int>(a.bodies.size());
  std::uniform_real_distribution<double> angle(-3.14159265358979323846, 3.14159265358979323846);
  auto distance = [&](const VecX& joints) {
    forwardKinematics(model, data, placedConfiguration(model, data, q_start, joints, c_I));
    return (toolPose(model, data, arm).translation() - p_I).norm();
  };
  std::vector<std::pair<double, VecX>> best;
  for (int k = 0; k < samples; ++k) {
    VecX joints = q_start.tail(model.nj);
    for (int i = 0; i < n; ++i) joints[a.first_joint + i] = angle(rng);
    best.emplace_back(distance(joints), joints);
  }
  std::sort(best.begin(), best.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  double least = best.front().first;
  for (int k = 0; k < std::min<int>(refined, static_cast<int>(best.size())); ++k) {
    VecX joints = best[k].second;
    for (int iteration = 0; iteration < 200; ++iteration) {
      forwardKinematics(model, data, placedConfiguration(model, data, q_start, joints, c_I));
      const Vec3 e = p_I - toolPose(model, data, arm).translation();
      least = std::min(least, e.norm());
      if (e.norm() < 1e-10) break;
      const MatX J = toolJacobian(model, data, arm).block(0, 6 + a.first_joint, 3, n);
      const VecX step = J.transpose() * (J * J.transpose() + 1e-4 * Mat3::Identity()).inverse() * e;
      joints.segment(a.first_joint, n) += step / std::max(1.0, step.cwiseAbs().maxCoeff() / 0.2);
      for (int i = 0; i < n; ++i)
        joints[a.first_joint + i] = std::remainder(joints[a.first_joint + i], 2 * 3.14159265358979323846);
    }
  }
  return least;
}

/// Classifies a case. `margin` as the planner's; `restarts` random restarts
/// of the independent inverse kinematics per arm.
inline Feasibility classifyCase(const Model& model, const BatteryCase& bc, double margin, int restarts, std::mt19937& rng) {
  Feasibility out;
  Data data(model);
  const CaptureTarget& t = bc.target;
  Box box;
  box.center = t.geometry.X_IT * t.geometry.p_TBox;
  box.R = t.geometry.X_IT.linear();
  box.half_size = 0.5 * t.geometry.box_size;
  // Penetration: the last link's capsules at the grasp frame.
  for (const Handle& h : t.handles) {
    const Arm& arm = model.arms[h.arm];
    const Body& tool = model.bodies[arm.bodies.back()];
    const Eigen::Isometry3d X_IG = t.graspPose(h);
    const Mat3 R = X_IG.linear();
    const Vec3 p_IL = X_IG.translation() - R * arm.p_LTool;
    for (const CollisionShape& s : tool.collision) {
      if (s.type != CollisionShape::Type::Capsule) continue;
      Capsule c;
      c.a = p_IL + R * s.from;
      c.b = p_IL + R * s.to;
      c.radius = s.radius;
      const double d = capsuleBoxDistance(c, box).distance;
      if (d < -1e-3) {
        out.klass = FeasibilityClass::Penetrating;
        out.arm = h.arm;
        out.penetration = -d;
        return out;
      }
    }
  }
  forwardKinematics(model, data, bc.start.q);
  const Vec3 c_I = centerOfMass(model, data);
  const double recoil = baseRecoilBound(model);
  for (const Handle& h : t.handles) {
    const Vec3 p_first = firstJointPosition(model, data, h.arm, bc.start.q);
    const double gap = (t.graspPose(h).translation() - p_first).norm() - armReach(model, h.arm) - recoil;
    if (gap > 0.0) {
      out.klass = FeasibilityClass::ProvenUnreachable;
      out.arm = h.arm;
      out.unreachable_lower_bound = gap;
      return out;
    }
  }
  // Independent IK, random restarts; every distinct posture is kept.
  std::uniform_real_distribution<double> angle(-3.14159265358979323846, 3.14159265358979323846);
  std::vector<std::vector<VecX>> postures(model.arms.size());
  for (const Handle& h : t.handles) {
    const Arm& arm = model.arms[h.arm];
    for (int r = 0; r < restarts; ++r) {
      VecX joints = bc.start.q.tail(model.nj);
      if (r > 0)
        for (std::size_t i = 0; i < arm.bodies.size(); ++i) joints[arm.first_joint + i] = angle(rng);
      if (independentIk(model, data, h.arm, t.graspPose(h), bc.start.q, c_I, joints))
        postures[h.arm].push_back(joints.segment(arm.first_joint, arm.bodies.size()));
    }
    if (postures[h.arm].empty()) return out;  // Undetermined
  }
  // Goal feasibility: random combinations, every arm at once, re-solved.
  out.klass = FeasibilityClass::ReachableGoalUnknown;
  std::vector<WorldObject> world{targetWorldObject(t.geometry)};
  const CollisionModel full(model, world);
  std::vector<std::pair<std::string, std::string>> touching;
  for (const Handle& h : t.handles) touching.emplace_back(model.bodies[model.arms[h.arm].bodies.back()].name, "target");
  const CollisionModel grasp = full.withAllowedPairs(touching);
  CollisionData cd_full(full), cd_grasp(grasp);
  std::uniform_real_distribution<double> unit01(0.0, 1.0);
  for (int attempt = 0; attempt < 8 * restarts; ++attempt) {
    VecX joints = bc.start.q.tail(model.nj);
    for (const Handle& h : t.handles) {
      const auto& list = postures[h.arm];
      const Arm& arm = model.arms[h.arm];
      joints.segment(arm.first_joint, arm.bodies.size()) = list[static_cast<std::size_t>(unit01(rng) * list.size()) % list.size()];
    }
    bool solved = true;
    for (int pass = 0; pass < 4 && solved; ++pass)
      for (const Handle& h : t.handles)
        solved = solved && independentIk(model, data, h.arm, t.graspPose(h), bc.start.q, c_I, joints);
    if (!solved) continue;
    if (!isClearAbove(grasp, cd_grasp, placedConfiguration(model, data, bc.start.q, joints, c_I), margin)) continue;
    // Pre-grasps: each tool moved back by its standoff, from the grasp.
    VecX pre = joints;
    bool pre_ok = true;
    for (int pass = 0; pass < 4 && pre_ok; ++pass)
      for (const Handle& h : t.handles) pre_ok = pre_ok && independentIk(model, data, h.arm, t.preGraspPose(h), bc.start.q, c_I, pre);
    if (!pre_ok || (pre - joints).cwiseAbs().maxCoeff() > 1.0) continue;
    if (!isClearAbove(full, cd_full, placedConfiguration(model, data, bc.start.q, pre, c_I), margin)) continue;
    out.klass = FeasibilityClass::GoalFeasible;
    return out;
  }
  return out;
}

}  // namespace srw::testing
