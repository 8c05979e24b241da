#pragma once
/// @file
/// The limits of what the workbench computes honestly, applied by every
/// loader: a number beyond them is refused at load (InputError naming the
/// file and field) instead of overflowing later into inf/NaN, a segfault in
/// FCL's GJK, or a run that never ends.
///
/// Why these values: all computations are in double precision with
/// tolerances stated in SI units (FCL's GJK/EPA tolerance ~1e-6 m, the
/// Dormand-Prince absolute tolerance 1e-13, the mass-matrix Cholesky). A
/// body 1e3 m across or 1e9 kg is beyond any spacecraft yet keeps products
/// such as m |p|^2 and |I| |w|^2 below ~1e25, far from overflow, while
/// the geometry's relative resolution stays near 1e-9 of its size. FCL's GJK
/// on a box of 1e200 m dereferences a degenerate simplex (a segfault); 1e150
/// throws "degenerate triangle": both are far beyond kMaxGeometrySize.
namespace srw::bounds {

/// Edge lengths, radii, cylinder lengths of collision shapes and target
/// boxes [m]: in [kMinGeometrySize, kMaxGeometrySize].
constexpr double kMinGeometrySize = 1e-6;
constexpr double kMaxGeometrySize = 1e3;
/// Positions inside a robot (mount points, joint offsets, centres of mass,
/// tool points, shape centres) [m]: |component| <= kMaxBodyOffset.
constexpr double kMaxBodyOffset = 1e3;
/// Positions in the inertial frame (base, target) [m]: |component| <=
/// kMaxPosition (1000 km: a close-range rendezvous frame).
constexpr double kMaxPosition = 1e6;
/// Body and target masses [kg].
constexpr double kMinMass = 1e-6;
constexpr double kMaxMass = 1e9;
/// Inertia matrix entries [kg m^2]: |entry| <= kMaxInertia; principal
/// moments above kMinInertia.
constexpr double kMaxInertia = 1e12;
constexpr double kMinInertia = 1e-15;
/// Base linear velocity [m/s] (orbital speed ~7.7e3 m/s).
constexpr double kMaxLinearVelocity = 1e4;
/// Base angular velocity and joint rates [rad/s] (1e3 rad/s ~ 10^4 rpm).
constexpr double kMaxAngularRate = 1e3;
/// Accelerations in trajectory knots [rad/s^2].
constexpr double kMaxAngularAcceleration = 1e6;
/// Joint angles [rad]: |q| <= kMaxJointAngle (many turns, still exact
/// enough in sin/cos).
constexpr double kMaxJointAngle = 1e3;
/// Durations of runs and trajectories [s] (about 11.6 days). Longer runs
/// overflow nothing but are refused by the projected-cost check anyway.
constexpr double kMaxDuration = 1e6;
/// Smallest time step (integration step, control period, output interval)
/// [s]: below it the step count of even a short run is unreasonable.
constexpr double kMinTimeStep = 1e-7;

}  // namespace srw::bounds
