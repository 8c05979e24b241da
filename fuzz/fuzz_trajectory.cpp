// libFuzzer target: the trajectory CSV readers, srw-trajectory/1 (core/) and
// srclear's configuration CSV (collision/); both read through core/csv_table.
#include "collision/trajectory_clearance.hpp"
#include "core/joint_trajectory.hpp"
#include "core/kinematics.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.csv");
  fuzz::expectOnlyInputErrors([&] { readJointTrajectoryCsv(file); });
  const Model& model = fuzz::referenceRobot();
  return fuzz::expectOnlyInputErrors([&] { loadTrajectoryCsv(model, file, neutralConfiguration(model)); });
}
