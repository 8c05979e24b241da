// The trajectory file format (srw-trajectory/1) and its quintic Hermite
// interpolation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/joint_trajectory.hpp"
#include "core/input_error.hpp"
#include "core/robot_file.hpp"

namespace srw {
namespace {

constexpr double kPi = 3.14159265358979323846;
const std::string kData = SRW_TEST_DATA_DIR "/control/";

JointTrajectory randomTrajectory(std::mt19937& rng, int knots, int coordinates) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), gap(0.1, 1.0);
  JointTrajectory trajectory;
  for (int c = 0; c < coordinates; ++c) trajectory.names.push_back("c" + std::to_string(c));
  double t = unit(rng);
  for (int k = 0; k < knots; ++k) {
    trajectory.time.push_back(t);
    t += gap(rng);
  }
  trajectory.position = MatX::Random(knots, coordinates);
  trajectory.rate = MatX::Random(knots, coordinates);
  trajectory.acceleration = MatX::Random(knots, coordinates);
  return trajectory;
}

TEST(JointTrajectoryFile, WritesAndReadsBackExactly) {
  std::mt19937 rng(31);
  const JointTrajectory written = randomTrajectory(rng, 7, 4);
  const JointTrajectory read = parseJointTrajectoryCsv(formatJointTrajectoryCsv(written), "memory");
  EXPECT_EQ(read.names, written.names);
  EXPECT_EQ(read.time, written.time);
  EXPECT_EQ(read.position, written.position);
  EXPECT_EQ(read.rate, written.rate);
  EXPECT_EQ(read.acceleration, written.acceleration);
}

TEST(JointTrajectoryFile, ReadsCommentsSpacesAndTheDocumentedHeader) {
  const JointTrajectory trajectory = parseJointTrajectoryCsv(
      "# srw-trajectory/1\n\ntime, a, a_rate, a_acc\n 0, 1, 2, 3\n# a comment between rows\n1.5,4,5,6\n", "memory");
  ASSERT_EQ(trajectory.knotCount(), 2);
  EXPECT_EQ(trajectory.names, std::vector<std::string>{"a"});
  EXPECT_EQ(trajectory.time[1], 1.5);
  EXPECT_EQ(trajectory.acceleration(1, 0), 6.0);
}

TEST(JointTrajectoryInterpolation, ExactAtKnots) {
  std::mt19937 rng(32);
  const JointTrajectory trajectory = randomTrajectory(rng, 9, 3);
  VecX p, v, a;
  for (int k = 0; k < trajectory.knotCount(); ++k) {
    trajectory.evaluate(trajectory.time[k], p, v, a);
    EXPECT_LT((p - trajectory.position.row(k).transpose()).norm(), 1e-12) << "knot " << k;
    EXPECT_LT((v - trajectory.rate.row(k).transpose()).norm(), 1e-11) << "knot " << k;
    EXPECT_LT((a - trajectory.acceleration.row(k).transpose()).norm(), 1e-10) << "knot " << k;
  }
}

// Quintic Hermite reproduces every polynomial of degree <= 5 exactly.
TEST(JointTrajectoryInterpolation, ReproducesQuinticsExactly) {
  const double c[6] = {0.3, -1.2, 0.7, 0.25, -0.4, 0.11};
  auto f = [&](double t, int derivative) {
    double value = 0.0;
    for (int i = derivative; i < 6; ++i) {
      double factor = 1.0;
      for (int d = 0; d < derivative; ++d) factor *= i - d;
      value += factor * c[i] * std::pow(t, i - derivative);
    }
    return value;
  };
  JointTrajectory trajectory;
  trajectory.names = {"x"};
  trajectory.time = {-1.0, -0.3, 0.4, 0.5, 1.7};
  const int m = 5;
  trajectory.position.resize(m, 1);
  trajectory.rate.resize(m, 1);
  trajectory.acceleration.resize(m, 1);
  for (int k = 0; k < m; ++k) {
    trajectory.position(k, 0) = f(trajectory.time[k], 0);
    trajectory.rate(k, 0) = f(trajectory.time[k], 1);
    trajectory.acceleration(k, 0) = f(trajectory.time[k], 2);
  }
  VecX p, v, a;
  for (double t = -0.99; t < 1.7; t += 0.0137) {
    trajectory.evaluate(t, p, v, a);
    EXPECT_NEAR(p[0], f(t, 0), 1e-12) << t;
    EXPECT_NEAR(v[0], f(t, 1), 1e-11) << t;
    EXPECT_NEAR(a[0], f(t, 2), 1e-10) << t;
  }
}

// C2: at an interior knot the acceleration's left and right limits agree,
// for arbitrary (non-smooth) knot data; the third derivative may jump.
TEST(JointTrajectoryInterpolation, AccelerationIsContinuousAtKnots) {
  std::mt19937 rng(33);
  const JointTrajectory trajectory = randomTrajectory(rng, 6, 2);
  VecX p_left, v_left, a_left, p_right, v_right, a_right;
  // Across a knot, the jump over [t_k - d, t_k + d] vanishes with d (~ jerk
  // * 2d) for a continuous quantity, and stays put for a discontinuous one.
  auto jumps = [&](double t, double d) {
    trajectory.evaluate(t - d, p_left, v_left, a_left);
    trajectory.evaluate(t + d, p_right, v_right, a_right);
    return Vec3((p_left - p_right).norm(), (v_left - v_right).norm(), (a_left - a_right).norm());
  };
  for (int k = 1; k + 1 < trajectory.knotCount(); ++k) {
    const Vec3 coarse = jumps(trajectory.time[k], 1e-6);
    const Vec3 fine = jumps(trajectory.time[k], 1e-8);
    for (int derivative = 0; derivative < 3; ++derivative)
      EXPECT_LT(fine[derivative], coarse[derivative] / 20.0 + 1e-9) << "knot " << k << ", derivative " << derivative;
    EXPECT_LT(fine[2], 1e-3);
  }
  // The check can fail: the third derivative does jump at knots.
  const double t = trajectory.time[2], d = 1e-5;
  VecX p, v, a_minus, a_plus, a_mid;
  trajectory.evaluate(t - 2 * d, p, v, a_minus);
  trajectory.evaluate(t - d, p, v, a_mid);
  const VecX jerk_left = (a_mid - a_minus) / d;
  trajectory.evaluate(t + d, p, v, a_mid);
  trajectory.evaluate(t + 2 * d, p, v, a_plus);
  const VecX jerk_right = (a_plus - a_mid) / d;
  EXPECT_GT((jerk_left - jerk_right).norm(), 1e-2);
}

TEST(JointTrajectoryInterpolation, HoldsTheEndPositionsAtRestOutside) {
  std::mt19937 rng(34);
  const JointTrajectory trajectory = randomTrajectory(rng, 4, 3);
  VecX p, v, a;
  trajectory.evaluate(trajectory.startTime() - 5.0, p, v, a);
  EXPECT_EQ(p, trajectory.position.row(0).transpose());
  EXPECT_EQ(v, VecX::Zero(3));
  EXPECT_EQ(a, VecX::Zero(3));
  trajectory.evaluate(trajectory.endTime() + 5.0, p, v, a);
  EXPECT_EQ(p, trajectory.position.row(3).transpose());
  EXPECT_EQ(v, VecX::Zero(3));
}

// The shipped deployment trajectory against the formula it was generated
// from (its header comment): q0 + (q1 - q0) g(t / 12), g = tau - sin(2 pi tau)/(2 pi).
TEST(JointTrajectoryInterpolation, FollowsTheSmoothFunctionBetweenKnots) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const JointTrajectory trajectory = readJointTrajectoryCsv(SRW_DATA_DIR "/scenarios/deploy_arms.csv");
  const TrajectoryBinding binding = bindTrajectory(model, trajectory, "deploy_arms.csv");
  const double T = 12.0, degree = kPi / 180.0;
  const double q0[7] = {-7.02, 155.24, -142.08, -13.15, -3.37, 0, 0};
  const double q1[3][7] = {{0, 100, -120, 20, 10, 30, 0}, {20, 120, -100, 0, -20, 0, 45}, {-20, 140, -90, -30, 0, -30, -45}};
  VecX p, v, a;
  double worst_position = 0.0, worst_acceleration = 0.0;
  for (double t = 0.05; t < T; t += 0.1) {
    trajectory.evaluate(t, p, v, a);
    const double tau = t / T;
    const double g = tau - std::sin(2 * kPi * tau) / (2 * kPi);
    const double g_dd = 2 * kPi * std::sin(2 * kPi * tau) / (T * T);
    for (int arm = 0; arm < 3; ++arm)
      for (int j = 0; j < 7; ++j) {
        const int column = binding.column[3 + 7 * arm + j];
        const double delta = (q1[arm][j] - q0[j]) * degree;
        worst_position = std::max(worst_position, std::abs(p[column] - (q0[j] * degree + delta * g)));
        worst_acceleration = std::max(worst_acceleration, std::abs(a[column] - delta * g_dd));
      }
  }
  EXPECT_LT(worst_position, 1e-7);      // h = 0.25 s: the error is O(h^6)
  EXPECT_LT(worst_acceleration, 1e-4);  // of accelerations up to ~0.04 rad/s^2
}

struct BadFile {
  const char* file;
  const char* field;    // expected in the error's field
  const char* problem;  // expected in the error's problem
};

TEST(JointTrajectoryFile, RejectsBadFilesNamingTheLine) {
  const BadFile cases[] = {
      {"non_monotonic_time.csv", "line 5, column 'time'", "strictly increasing"},
      {"wrong_column_count.csv", "line 4", "expected 64 fields"},
      {"bad_header.csv", "coordinate 'arm2/link3'", "arm2/link3_acc"},
      {"not_a_number.csv", "line 4, column 'arm1/link2_rate'", "'abc'"},
      {"single_row.csv", "", "at least two rows"},
      {"no_such_file.csv", "", "cannot open"},
  };
  for (const BadFile& bad : cases) {
    try {
      readJointTrajectoryCsv(kData + bad.file);
      ADD_FAILURE() << bad.file << " was accepted";
    } catch (const InputError& error) {
      EXPECT_EQ(error.file(), kData + bad.file);
      EXPECT_NE(error.field().find(bad.field), std::string::npos) << bad.file << ": " << error.what();
      EXPECT_NE(error.problem().find(bad.problem), std::string::npos) << bad.file << ": " << error.what();
    }
  }
}

TEST(JointTrajectoryFile, BindsToTheRobotOrSaysWhatIsMissing) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const TrajectoryBinding binding = bindTrajectory(model, readJointTrajectoryCsv(kData + "valid_small.csv"), "x");
  EXPECT_EQ(binding.column[0], -1);  // no base columns: attitude reference zero
  EXPECT_EQ(binding.column[3], 0);   // arm1/link1 is the first coordinate of the file
  EXPECT_EQ(binding.column[23], 20);
  const BadFile cases[] = {{"missing_joint.csv", "header", "arm3/link7"},
                           {"unknown_coordinate.csv", "arm4/link1", "not a control coordinate"},
                           {"partial_base.csv", "header", "base_roll, base_pitch, base_yaw"}};
  for (const BadFile& bad : cases) {
    const JointTrajectory trajectory = readJointTrajectoryCsv(kData + bad.file);
    try {
      bindTrajectory(model, trajectory, bad.file);
      ADD_FAILURE() << bad.file << " was accepted";
    } catch (const InputError& error) {
      EXPECT_NE(error.field().find(bad.field), std::string::npos) << error.what();
      EXPECT_NE(error.problem().find(bad.problem), std::string::npos) << error.what();
    }
  }
}

TEST(JointTrajectory, NamesTheControlCoordinates) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  const std::vector<std::string> names = controlCoordinateNames(model);
  ASSERT_EQ(names.size(), 24u);
  EXPECT_EQ(names[0], "base_roll");
  EXPECT_EQ(names[2], "base_yaw");
  EXPECT_EQ(names[3], "arm1/link1");
  EXPECT_EQ(names[23], "arm3/link7");
}

}  // namespace
}  // namespace srw
