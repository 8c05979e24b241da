// rollPitchYawFromRotation inverts rotationFromRollPitchYaw (R = Rz Ry Rx),
// including at and near the pitch = +-pi/2 singularity, where only roll -+ yaw
// is determined and reading roll and yaw off R separately loses the rotation
// (the URDF export of a joint origin with pitch pi/2 did).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/rotation.hpp"

namespace srw {
namespace {

TEST(RotationRoundTrip, RollPitchYawReproducesTheRotationEverywhere) {
  std::mt19937 rng(1217);
  std::uniform_real_distribution<double> angle(-3.14159265358979323846, 3.14159265358979323846);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double half_pi = 1.5707963267948966;
  double worst = 0.0;
  for (int trial = 0; trial < 3000; ++trial) {
    double pitch = 0.5 * angle(rng);
    if (trial % 3 == 1) pitch = (trial % 2 ? half_pi : -half_pi);  // at the singularity
    if (trial % 3 == 2) pitch = (trial % 2 ? half_pi : -half_pi) - std::pow(10.0, -2.0 - 14.0 * std::abs(unit(rng)));
    const Mat3 R = rotationFromRollPitchYaw(Vec3(angle(rng), pitch, angle(rng)));
    const Vec3 rpy = rollPitchYawFromRotation(R);
    worst = std::max(worst, (rotationFromRollPitchYaw(rpy) - R).norm());
    EXPECT_LE(std::abs(rpy[1]), half_pi + 1e-15);
  }
  EXPECT_LT(worst, 4e-15);  // ~20 ulp; the old yaw formula gave O(1) at the singularity
}

// Away from the singularity the angles themselves come back.
TEST(RotationRoundTrip, AnglesComeBackAwayFromTheSingularity) {
  std::mt19937 rng(1218);
  std::uniform_real_distribution<double> angle(-3.1, 3.1), pitch(-1.4, 1.4);
  for (int trial = 0; trial < 1000; ++trial) {
    const Vec3 rpy(angle(rng), pitch(rng), angle(rng));
    EXPECT_LT((rollPitchYawFromRotation(rotationFromRollPitchYaw(rpy)) - rpy).norm(), 1e-14);
  }
}

}  // namespace
}  // namespace srw
