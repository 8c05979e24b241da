// Issue 11, defect 1: FCL's GJK segfaulted (exit 139) on a target box of
// 1e200 m and threw "degenerate triangle" at 1e150. Sizes are now bounded at
// load (core/input_bounds.hpp) and shapes built in code are refused before
// they reach FCL; at the largest accepted size the distance queries stay
// finite and agree in sign with a geometric classification.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>

#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/input_bounds.hpp"
#include "core/kinematics.hpp"
#include "tests/support/reference_robot.hpp"
#include "tests/support/run_command.hpp"
#include "tests/support/temporary_directory.hpp"

namespace srw {
namespace {

std::string targetWithBox(const std::filesystem::path& dir, const std::string& size) {
  const std::filesystem::path file = dir / "T.yaml";
  std::ofstream(file) << "format: srw-target/1\npose: {position: [3.4, 0, 0]}\nbox: {size: [" << size << "]}\n";
  return file.string();
}

TEST(BoundedGeometry, TheIssueReproducersAreBadInputNotACrash) {
  const testing::TemporaryDirectory dir("bounded_geometry");
  for (const std::string size : {"1e200, 1e200, 1", "1e300, 1e300, 1", "1e308, 1e308, 1", "1e150, 1, 1", "1, 1e400, 1",
                                 "1001, 1, 1"}) {
    const std::string target = targetWithBox(dir.path(), size);
    const testing::CommandResult run =
        testing::runCommand(SRW_APPS_DIR "/srclear",
                            {SRW_DATA_DIR "/robots/he2013.yaml", "--state", SRW_DATA_DIR "/states/paper_initial.yaml",
                             "--target", target},
                            dir.path());
    EXPECT_EQ(run.exit_code, 2) << size << ": " << run.err;
    EXPECT_NE(run.err.find("T.yaml: box.size["), std::string::npos) << size << ": " << run.err;
  }
  // The largest accepted box works.
  const testing::CommandResult run = testing::runCommand(
      SRW_APPS_DIR "/srclear",
      {SRW_DATA_DIR "/robots/he2013.yaml", "--state", SRW_DATA_DIR "/states/paper_initial.yaml", "--target",
       targetWithBox(dir.path(), "1000, 1000, 1000")},
      dir.path());
  EXPECT_EQ(run.exit_code, 1) << run.out << run.err;  // the base is inside it: a collision, reported
}

TEST(BoundedGeometry, AShapeBuiltInCodeBeyondTheLimitNeverReachesFcl) {
  WorldObject huge;
  huge.name = "huge";
  huge.shape.type = CollisionShape::Type::Box;
  huge.shape.size = Vec3(1e200, 1e200, 1.0);
  huge.shape.center = Vec3(3.4, 0, 0);
  EXPECT_THROW(CollisionModel(testing::referenceRobot(), {huge}), std::invalid_argument);
  huge.shape.size = Vec3(1e150, 1, 1);
  EXPECT_THROW(CollisionModel(testing::referenceRobot(), {huge}), std::invalid_argument);
}

// Boxes of the largest accepted size at random poses (seeded): the minimum
// distance is finite, negative when the base's centre lies well inside the
// box and positive when the whole robot (within 6 m of the base's centre)
// lies well outside the box's circumscribed sphere.
TEST(BoundedGeometry, TheLargestBoxesGiveFiniteDistancesOfTheRightSign) {
  const Model& model = testing::referenceRobot();
  const VecX q = testing::stowedState().q;
  std::mt19937 random(20261218);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double edge = bounds::kMaxGeometrySize;
  int inside = 0, outside = 0;
  for (int trial = 0; trial < 40; ++trial) {
    WorldObject box;
    box.name = "target";
    box.shape.type = CollisionShape::Type::Box;
    box.shape.size = Vec3(edge, edge * (0.5 + 0.5 * std::abs(unit(random))), edge);
    box.shape.R_BodyShape = Eigen::Quaterniond(Eigen::Vector4d(unit(random), unit(random), unit(random), unit(random)).normalized()).toRotationMatrix();
    // Half the cases near the base (inside the box), half far away.
    const bool near = trial % 2 == 0;
    const Vec3 direction = Vec3(unit(random), unit(random), unit(random)).normalized();
    box.shape.center = near ? Vec3(direction * 0.3 * box.shape.size.minCoeff() * unit(random))
                            : Vec3(direction * (0.5 * box.shape.size.norm() + 10.0 + 100.0 * std::abs(unit(random))));
    const CollisionModel cm(model, {box});
    CollisionData cd(cm);
    const ClearanceResult result = clearance(cm, cd, q);
    ASSERT_GE(result.minimum.pair, 0);
    ASSERT_TRUE(std::isfinite(result.minimum.distance)) << trial;
    if (near) {
      EXPECT_LT(result.minimum.distance, 0.0) << trial;
      ++inside;
    } else {
      EXPECT_GT(result.minimum.distance, 0.0) << trial;
      ++outside;
    }
  }
  EXPECT_EQ(inside, 20);
  EXPECT_EQ(outside, 20);
}

}  // namespace
}  // namespace srw
