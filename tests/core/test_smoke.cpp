// The reference robot loads and its mass matrix factors; the detailed
// physics checks live in the other files of this folder.
#include <gtest/gtest.h>

#include "core/dynamics.hpp"
#include "core/robot_file.hpp"
#include "tests/support/random_state.hpp"

namespace srw {
namespace {

TEST(ReferenceRobot, TotalMassIsTheTablesSum) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  // Table 3: base 3600 kg plus three arms of 5 + 25 + 25 + 3.5 + 3.5 + 2 + 6 kg.
  EXPECT_NEAR(model.total_mass, 3600.0 + 3 * (5 + 25 + 25 + 3.5 + 3.5 + 2 + 6), 1e-9);
  EXPECT_EQ(model.nv, 27);
  EXPECT_EQ(model.nq, 28);
}

TEST(ReferenceRobot, SparseFactorSolvesLikeDenseCholesky) {
  const Model model = loadRobotFile(SRW_DATA_DIR "/robots/he2013.yaml");
  Data data(model);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    const VecX q = testing::randomConfiguration(model, rng);
    const VecX u = testing::randomSpeeds(model, rng);
    const VecX Q = testing::randomSpeeds(model, rng, 10.0, 10.0);
    const VecX u_dot = forwardDynamics(model, data, q, u, Q);
    const VecX dense = data.M.llt().solve(Q - data.Q_N);
    EXPECT_LT((u_dot - dense).norm(), 1e-10 * (1.0 + dense.norm()));
  }
}

}  // namespace
}  // namespace srw
