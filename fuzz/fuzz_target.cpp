// libFuzzer target: target files (srw-target/1, collision/), and a distance
// query against whatever the loader accepted: a size the loader lets through
// must be one FCL's GJK handles (issue 11: a box of 1e200 m segfaulted).
#include "collision/clearance.hpp"
#include "collision/target_file.hpp"
#include "core/kinematics.hpp"
#include "fuzz/fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace srw;
  const std::string file = fuzz::writeInput(data, size, "input.yaml");
  return fuzz::expectOnlyInputErrors([&] {
    const Target target = loadTargetFile(file);
    const Model& model = fuzz::referenceRobot();
    const CollisionModel cm(model, {targetWorldObject(target)});
    CollisionData cd(cm);
    clearance(cm, cd, neutralConfiguration(model));
  });
}
